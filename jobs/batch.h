// `spbpm batch`: runs a queue of scenes one after another, each to its target,
// unattended; `spbpm batch status` tells how far a queue has got.
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace spbpm {

/// Exit statuses of `spbpm batch` (1 and 2 are the command's own: a bad queue
/// file or command line; 128 + N: stopped by signal N, resumable).
constexpr int kBatchAllMet = 0;       // every job finished at its target
constexpr int kBatchSomeUnmet = 3;    // every job finished, some short of their target (time limit)
constexpr int kBatchSomeFailed = 4;   // some job failed (its reason is in the journal and the report)
constexpr int kBatchRegression = 5;   // --check: some render disagrees with its reference

struct BatchOptions {
    bool dryRun = false;    // show the plan and predicted times; render nothing
    bool check = false;     // compare each job that names a reference with it
    std::string outputDir;  // instead of the queue's output_dir, when not empty
    std::string backend;    // instead of the queue's backend (local | slurm), when not empty
    std::string junit;      // a JUnit XML report to write, when not empty
    bool rerun = false;     // render every job again from its first iteration (a new build's regression run)
};

/// One job's row of `spbpm batch status`.
struct JobStatusRow {
    std::string job, state;              // state: pending, running, interrupted, done or failed
    double error = 0;                    // the estimated error reached (infinite: none yet)
    std::optional<double> target;        // the accuracy asked for
    std::optional<double> secondsUsed;   // rendering so far (none: not started)
    std::optional<double> secondsLeft;   // predicted (none: done, up to date, or failed)
    bool leftFromCostModel = false;      // secondsLeft fitted to the job's history; else its time limit's rest
    std::string note;                    // why it failed or stopped, or Slurm's state of it
    std::string output;                  // its EXR
    std::string preview;                 // its live preview's EXR while it renders (or was interrupted), else ""
};

/// What `spbpm batch status` shows of a queue.
struct BatchStatus {
    std::string backend;            // local or slurm
    bool running = false;           // a batch runs on the queue's output folder (on Slurm: always said)
    std::string slurmUnavailable;   // why Slurm's view is missing, or empty
    std::vector<JobStatusRow> jobs; // in the order they run
};

BatchStatus batchStatus(const std::string& queueFile, const BatchOptions& options);

/// Runs the queue here (local), or submits it to Slurm and returns (slurm).
int runBatch(const std::string& queueFile, const BatchOptions& options);
/// Prints a table of the queue's jobs: state, accuracy reached, time used and
/// left, and Slurm's view of those on Slurm.
int printBatchStatus(const std::string& queueFile, const BatchOptions& options);

/// What a Slurm batch script runs on a node (slurm_backend.h): one task of a
/// job (task: the split job's task index), a split job's merge, or, from the
/// command line, the cancellation of the queue's Slurm jobs.
int runBatchTask(const std::string& queueFile, const BatchOptions& options, const std::string& job, int64_t task);
int runBatchMerge(const std::string& queueFile, const BatchOptions& options, const std::string& job);
int cancelBatch(const std::string& queueFile, const BatchOptions& options);

/// `spbpm batch update-references`: copies each job's render (NAME.exr and its
/// NAME.json) onto its reference, for the jobs that are done, up to date, met
/// their target and agree with the reference they have (all of them, with
/// acceptRegressions: a change meant to alter the images). Returns 0 when
/// every job with a reference was promoted, kBatchSomeFailed otherwise.
int updateReferences(const std::string& queueFile, const BatchOptions& options, bool acceptRegressions);

}  // namespace spbpm
