// What is known of each job of a queue, from the journal and the files the job
// left: what `spbpm batch status`, the dry run and the morning report show.
#pragma once
#include <optional>
#include <vector>
#include "integrators/common/render_stats.h"
#include "jobs/job_process.h"
#include "jobs/journal.h"

namespace spbpm {

/// A prediction of the seconds a job still needs.
struct TimeLeft {
    double seconds = 0;
    bool fromCostModel = false;  // fitted to the job's history; else the rest of its time limit (an upper bound)
};

struct JobSummary {
    const Job* job = nullptr;
    JobFiles files;
    JobRecord record;                   // a pending record when the journal has none
    RenderSettings settings;            // the scene's render block and the queue's layers
    std::optional<RenderStats> stats;   // NAME.json when done, else the live status of its last run
    std::string spec;                   // the job's Job::specText now (it reads the scene file: once)
    /// The finished job has none; the others what the cost model (or the time limit) gives.
    TimeLeft timeLeft() const;
    /// The job is done, and rendered from the queue entry it has now.
    bool upToDate() const;
};

/// OUTPUT_DIR/journal.json.
std::string journalPath(const Queue& queue);

/// Marks the job done, with the figures of its NAME.json; throws when that
/// cannot be read.
void recordFinished(JobRecord& record, const JobFiles& files, const RenderSettings& settings);

/// One job of the queue.
JobSummary summarize(const Queue& queue, const Journal& journal, const Job& job);
/// The queue's jobs, in the order they run.
std::vector<JobSummary> summarize(const Queue& queue, const Journal& journal);

}  // namespace spbpm
