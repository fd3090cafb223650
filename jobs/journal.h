// The batch's memory across runs: one record per job, in OUTPUT_DIR/journal.json,
// rewritten atomically at every change of state. After a crash, a kill -9 or a
// power loss, the next `spbpm batch` reads it to skip the jobs already done and to
// resume the one that was running from its checkpoint.
#pragma once
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <map>
#include <optional>
#include <string>
#include "output/timestamp.h"  // localTimeNow, which the journal's records hold

namespace spbpm {

enum class JobState {
    Pending,      // not started yet
    Running,      // started and not ended: on the next run, resumed from its checkpoint
    Interrupted,  // stopped by a signal after a checkpoint: resumed on the next run
    Done,         // rendered and written
    Failed,       // gave up, for the reason recorded
};
const char* toString(JobState state);

/// Whether a job's render agrees with its reference (`spbpm batch --check`).
struct CheckResult {
    double error = 0;      // the relative RMS error against the reference
    double tolerance = 0;  // the most it may be
    std::string problem;   // why the two could not be compared ("" when they were): a failed check
    bool passed() const { return problem.empty() && error <= tolerance; }
};
/// A check as the journal, the trend and report.json hold it: {error,
/// tolerance, passed, problem (only when there is one)}, and back.
nlohmann::json checkJson(const CheckResult& check);
CheckResult checkFromJson(const nlohmann::json& j);
/// "2.04% against the reference, at most 3.30%", or "cannot compare: REASON".
std::string checkText(const CheckResult& check);

struct JobRecord {
    JobState state = JobState::Pending;
    int attempts = 0;         // processes started for the job, over every run
    std::string reason;       // why it failed (or why the last attempt did)
    std::string spec;         // the queue entry it was rendered from (Job::specText)
    std::string started, ended;  // local times, ISO 8601
    // Of the finished render:
    std::string stopReason;   // accuracy | time_limit | iterations
    bool metTarget = false;   // stopped at its accuracy target (or had none to meet)
    std::optional<double> target;
    double estimatedError = 0, seconds = 0;
    int64_t iterations = 0;
    uint64_t rays = 0;
    std::optional<CheckResult> check;
    // On Slurm: the job ID of its task ("57_2", an array's task) or, for a
    // split job, of its tasks' array ("57") and of its merge ("58").
    std::string slurmJob, slurmMerge;
    int failures = 0;  // on Slurm: attempts that crashed or failed, each requeued while at most `retries`
};

/// What the report calls a job's outcome: its state, or for one done, "met"
/// (its target), "short" (of it) or "regression" (its check failed).
std::string verdictOf(const JobRecord& record);

/// Whether a job's live preview is worth showing: it renders, or was
/// interrupted (and its preview shows its checkpoint).
inline bool previewShown(const JobRecord& r) { return r.state == JobState::Running || r.state == JobState::Interrupted; }

class Journal {
public:
    /// The journal at path, or an empty one when there is none yet. A journal
    /// that cannot be read begins afresh (warning() says so), and its first
    /// save() sets the old file aside as path.unreadable.
    static Journal open(const std::string& path);
    const std::string& warning() const { return warning_; }

    JobRecord& operator[](const std::string& job) { return records_[job]; }
    const JobRecord* find(const std::string& job) const;
    /// Writes the whole journal atomically. Throws std::runtime_error when it
    /// cannot be written (a full disk): the caller keeps its records and goes on.
    void save();
    /// Reads the journal at path, lets `change` edit it and saves it, all under
    /// an flock of path.lock: on Slurm every task, on whichever node, updates
    /// its own job's record while the others update theirs. Throws like save().
    static void update(const std::string& path, const std::function<void(Journal&)>& change);

private:
    std::string path_, warning_;
    bool unreadable_ = false;
    std::map<std::string, JobRecord> records_;
};

}  // namespace spbpm
