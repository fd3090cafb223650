// One job of a queue, rendered in a process of its own: a crash of the render
// (a segfault, an abort, the out-of-memory killer) ends that process only, and
// the queue goes on. The child resumes from the job's checkpoint, checkpoints
// every few minutes and when SIGINT or SIGTERM asks it to stop, and writes its
// outputs only once the render is finished.
#pragma once
#include <atomic>
#include <string>
#include "jobs/queue.h"

namespace spbpm {

/// Where a job's files live: the outputs beside each other in the output folder,
/// the checkpoint and the live status in its .spbpm folder. A task of a split
/// job has a log, checkpoint and status of its own (NAME.task-K.*); the
/// outputs are the merge's.
struct JobFiles {
    std::string exr, png, json, log;
    std::string preview;     // the live preview's EXR (its PNG beside it), while the job renders
    std::string checkpoint;  // the accumulated film and stats, to resume from
    std::string status;      // the render's stats, rewritten every few seconds while it runs

    JobFiles(const Queue& queue, const Job& job, const IterationSlice& slice = {});
    /// The folder of the batch's own files (journal lock, checkpoints).
    static std::string stateFolder(const Queue& queue);
};

/// How a job's process ended.
struct JobOutcome {
    enum Kind {
        Finished,     // rendered, and its outputs written
        InputError,   // the scene (or a file it names) is broken: no retry helps
        Failed,       // an error the next attempt may not meet (a write failed, a disk was full)
        Interrupted,  // a signal stopped it; its checkpoint holds the work
        Crashed,      // it died of a signal, or was killed for running far past its time limit
    } kind;
    std::string reason;
};

/// Starts the job's process, waits for it and says how it ended. While it
/// runs, SIGINT and SIGTERM reaching the batch are passed on to it (and it gets
/// SIGTERM if the batch itself dies). `attempt` numbers the job's processes, for its log.
/// A task of a split job renders its slice of the iterations (of `iterations:`,
/// its share), shares its checkpoint with the other tasks every
/// kSplitShareSeconds at most, stops once their films together meet the
/// accuracy target, and leaves its final checkpoint for the merge.
JobOutcome runJobProcess(const Queue& queue, const Job& job, int attempt, const IterationSlice& slice = {});

/// How often a split job's tasks checkpoint, and so see each other's progress
/// (the queue's checkpoint_interval, when shorter).
constexpr double kSplitShareSeconds = 20;

/// The signal (SIGINT or SIGTERM) that asked the batch to stop, or 0.
int stopSignal();
/// Makes SIGINT and SIGTERM set stopSignal() and reach the running job.
void installStopHandlers();

}  // namespace spbpm
