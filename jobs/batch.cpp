#include "jobs/batch.h"
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include "core/build_info.h"
#include "core/timer.h"
#include "jobs/job_process.h"
#include "jobs/job_summary.h"
#include "jobs/journal.h"
#include "film/accuracy.h"
#include "output/atomic_file.h"
#include "output/exr.h"
#include "output/progress_line.h"
#include "output/render_outputs.h"
#include "output/stats_json.h"
#include "jobs/report.h"
#include "jobs/junit_report.h"
#include "jobs/trend.h"
#include "jobs/slurm_backend.h"
#include "scene/scene.h"

namespace spbpm {

namespace {

/// How far the check lets a render's error against its reference exceed what
/// both claim: e <= kCheckMargin * sqrt(e_render^2 + e_reference^2), the
/// margin covering the measured spread of the estimated error about the true
/// one (docs/method.md, "Error estimate": 0.7 to 1.4 of it on the project's scenes).
constexpr double kCheckMargin = 1.5;
constexpr double kLockWaitSeconds = 15;

/// One `spbpm batch` per output folder at a time: the journal has one writer.
/// The lock is an flock, so it goes with the process (and its job's process),
/// however they end.
class BatchLock {
public:
    explicit BatchLock(const std::string& path) {
        fd_ = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
        if (fd_ < 0) throw std::runtime_error("cannot create '" + path + "': " + std::strerror(errno));
        Timer waited;
        bool told = false;
        while (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
            if (waited.seconds() > kLockWaitSeconds)
                throw std::runtime_error("another spbpm batch is running on this output folder (lock '" + path + "')");
            if (!told) std::printf("waiting for the spbpm batch still running on this output folder...\n");
            told = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
        }
    }
    ~BatchLock() { ::close(fd_); }

private:
    int fd_;
};

/// The error a reference claims for itself: `estimated_error` in its sidecar JSON, or 0.
double referenceError(const std::string& reference) {
    const auto text = readFileText(withExtension(reference, ".json"));
    if (!text) return 0;
    try {
        return nlohmann::json::parse(*text).value("estimated_error", 0.0);
    } catch (const std::exception&) {
        return 0;
    }
}

/// The check of a finished render against its reference; a failed one, with
/// its problem, when the two cannot be compared.
CheckResult checkAgainstReference(const Job& job, const JobFiles& files, const JobRecord& record) {
    try {
        if (!std::isfinite(record.estimatedError))
            throw std::runtime_error("the render has no error estimate to check against (it needs 64 iterations)");
        const double error = relativeRmsError(readExr(files.exr), readExr(job.reference));
        return {error, kCheckMargin * std::hypot(record.estimatedError, referenceError(job.reference)), ""};
    } catch (const std::exception& e) {
        return {INFINITY, 0, e.what()};
    }
}

Queue loadQueue(const std::string& file, const BatchOptions& options) {
    Queue queue = Queue::load(file);
    if (!options.outputDir.empty()) queue.outputDir = std::filesystem::absolute(options.outputDir).lexically_normal().string();
    if (!options.backend.empty()) queue.backend = options.backend;
    return queue;
}

std::string lockPath(const Queue& queue) { return (std::filesystem::path(JobFiles::stateFolder(queue)) / "lock").string(); }

/// Whether some spbpm batch holds the queue's output folder now.
bool batchRunning(const Queue& queue) {
    const int fd = ::open(lockPath(queue).c_str(), O_RDONLY);
    if (fd < 0) return false;
    const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    ::close(fd);
    return held;
}

/// Temporaries of writes that a kill -9 cut short. Only ours can be there:
/// the lock keeps every other batch, and every job's process, away.
void removeStaleTemporaries(const Queue& queue) {
    for (const std::string& folder : {queue.outputDir, JobFiles::stateFolder(queue)}) {
        std::error_code ec;
        for (const auto& entry : std::filesystem::directory_iterator(folder, ec))
            if (entry.path().filename().string().find(".tmp.") != std::string::npos) std::filesystem::remove(entry.path(), ec);
    }
}

class BatchRun {
public:
    BatchRun(const Queue& queue, const BatchOptions& options)
        : queue_(queue), options_(options), journal_(Journal::open(journalPath(queue))),
          rerunMarker_((std::filesystem::path(JobFiles::stateFolder(queue)) / "rerun").string()) {
        if (!journal_.warning().empty()) std::fprintf(stderr, "spbpm: warning: %s\n", journal_.warning().c_str());
        if (options_.rerun) beginRerun();
    }

    int run() {
        const int n = int(queue_.jobs.size());
        for (int i = 0; i < n && !stopSignal(); ++i) {
            const Job& job = queue_.jobs[size_t(i)];
            try {
                runJob(job, i + 1, n);
            } catch (const std::exception& e) {  // the batch's own trouble with one job ends only that job
                fail(journal_[job.name], e.what());
                std::printf("    failed: %s\n", e.what());
                save();
            }
        }
        save();
        if (!stopSignal()) endRerun();
        return exitStatus();
    }

private:
    void runJob(const Job& job, int index, int count) {
        const JobSummary summary = summarize(queue_, journal_, job);
        JobRecord& r = journal_[job.name];
        std::printf("[%d/%d] %s: ", index, count, job.name.c_str());
        // --rerun renders every job from its first iteration, once (a rerun
        // stopped by a signal and run again goes on from where it stopped).
        const bool again = rerunPending_.count(job.name) > 0;
        if (summary.upToDate() && !again) {
            std::printf("done earlier, %s\n", describe(r).c_str());
            if (options_.check) check(job, summary.files, r);
            return;
        }
        if (again) startOver(job, summary.files, r);
        std::printf("%s\n", r.state == JobState::Pending ? "starting" : ("resuming (was " + std::string(toString(r.state)) + ")").c_str());
        std::fflush(stdout);
        r.spec = summary.spec;
        r.started = localTimeNow();
        r.check.reset();
        for (int attempt = 1;; ++attempt) {
            r.state = JobState::Running;
            ++r.attempts;
            save();
            const JobOutcome outcome = runJobProcess(queue_, job, r.attempts);
            r.ended = localTimeNow();
            if (outcome.kind == JobOutcome::Finished) {
                try {
                    recordFinished(r, summary.files, summary.settings);
                } catch (const std::exception& e) {
                    fail(r, std::string("its record cannot be read: ") + e.what());
                }
                break;
            }
            r.reason = outcome.reason;
            if (outcome.kind == JobOutcome::Interrupted) {
                r.state = JobState::Interrupted;
                break;
            }
            const bool retry = outcome.kind != JobOutcome::InputError && attempt <= job.retries && !stopSignal();
            if (retry) std::printf("    attempt %d: %s; trying again\n", attempt, outcome.reason.c_str());
            else {
                fail(r, outcome.reason);
                break;
            }
        }
        std::printf("    %s\n", describe(r).c_str());
        if (options_.check && r.state == JobState::Done) check(job, summary.files, r);
        if (r.state == JobState::Done) addToTrend(job, r);
        save();
    }

    /// The jobs a rerun has still to start over: every job of the queue, kept
    /// in .spbpm/rerun with this build's commit (each name struck off as its
    /// render starts over) until a run completes the queue; or, when a signal
    /// stopped a rerun of this same build, those it had not reached.
    void beginRerun() {
        try {
            if (const auto text = readFileText(rerunMarker_)) {
                const nlohmann::json marker = nlohmann::json::parse(*text);
                if (marker.at("commit") == spbpmCommit()) {
                    rerunPending_ = marker.at("jobs").get<std::set<std::string>>();
                    std::printf("going on with the rerun a signal stopped: %zu jobs still to start over\n", rerunPending_.size());
                    return;
                }
            }
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: '%s' cannot be read (%s): the rerun starts over\n", rerunMarker_.c_str(), e.what());
        }
        for (const Job& job : queue_.jobs) rerunPending_.insert(job.name);
        saveRerun();
    }

    /// A run that completes the queue ends any rerun; one stopped earlier and
    /// not gone on with leaves the jobs it had not reached as they were.
    void endRerun() const {
        std::error_code ec;
        if (!std::filesystem::exists(rerunMarker_, ec)) return;
        if (!options_.rerun)
            std::printf("the rerun stopped earlier ends here: the jobs it had not reached keep their renders\n");
        std::filesystem::remove(rerunMarker_, ec);
    }

    void saveRerun() const {
        try {
            writeTextFileAtomically(rerunMarker_, nlohmann::json({{"commit", spbpmCommit()}, {"jobs", rerunPending_}}).dump());
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: %s (a stopped rerun will start over)\n", e.what());
        }
    }

    /// --rerun: the render's checkpoint and status go, so that it renders from
    /// the first iteration (its outputs stay until the new ones replace them).
    void startOver(const Job& job, const JobFiles& files, JobRecord& r) {
        std::error_code ignored;
        std::filesystem::remove(files.checkpoint, ignored);
        std::filesystem::remove(files.status, ignored);
        r.state = JobState::Pending;
        rerunPending_.erase(job.name);
        saveRerun();
    }

    void addToTrend(const Job& job, const JobRecord& r) const {
        try {
            appendTrendPoint(queue_, trendPointOf(job.name, r));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: no trend point: %s\n", e.what());
        }
    }

    void fail(JobRecord& r, const std::string& reason) {
        r.state = JobState::Failed;
        r.reason = reason;
    }

    void check(const Job& job, const JobFiles& files, JobRecord& r) {
        if (job.reference.empty()) return;
        r.check = checkAgainstReference(job, files, r);
        std::printf("    check: %s: %s\n", checkText(*r.check).c_str(), r.check->passed() ? "ok" : "REGRESSION");
    }

    std::string describe(const JobRecord& r) const {
        if (r.state == JobState::Failed) return "failed: " + r.reason;
        const char* verdict = !r.target ? "finished" : r.metTarget ? "met its target" : "stopped short of its target";
        if (r.state == JobState::Interrupted) return "interrupted; resumes on the next run";
        char buf[256];
        std::snprintf(buf, sizeof buf, "%s: error %s%s%s in %.1f s, %lld iterations (%s)",
                      verdict, percentText(r.estimatedError).c_str(),
                      r.target ? " for " : "", r.target ? percentText(*r.target).c_str() : "", r.seconds,
                      (long long)r.iterations, r.stopReason.c_str());
        return buf;
    }

    /// The journal and the report, after every change: a crash loses neither.
    /// A failure to write them (a full disk) is told and the queue goes on.
    void save() {
        try {
            journal_.save();
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: %s\n", e.what());
        }
        const std::vector<JobSummary> jobs = summarize(queue_, journal_);
        try {
            writeReport(queue_, jobs);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: no report: %s\n", e.what());
        }
        try {
            if (!options_.junit.empty()) writeJunitReport(options_.junit, queue_, jobs, options_.check);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: no JUnit report: %s\n", e.what());
        }
    }

    int exitStatus() const {
        if (stopSignal()) return 128 + stopSignal();
        bool failed = false, regression = false, unmet = false;
        for (const Job& job : queue_.jobs) {
            const JobRecord* r = journal_.find(job.name);
            failed |= !r || r->state != JobState::Done;
            regression |= r && options_.check && r->check && !r->check->passed();
            unmet |= r && !r->metTarget;
        }
        return failed ? kBatchSomeFailed : regression ? kBatchRegression : unmet ? kBatchSomeUnmet : kBatchAllMet;
    }

    const Queue& queue_;
    BatchOptions options_;
    Journal journal_;
    std::string rerunMarker_;
    std::set<std::string> rerunPending_;  // --rerun: the jobs whose render has still to start over
};

std::string seconds(double s) {
    char buf[32];
    if (s >= 3600) std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
    else if (s >= 60) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
    else std::snprintf(buf, sizeof buf, "%.0f s", s);
    return buf;
}

std::string timeLeftText(const TimeLeft& left) { return (left.fromCostModel ? "~" : "<= ") + seconds(left.seconds); }

/// The dry run: the order, the settings that decide each job's length, a
/// prediction, and whether each scene loads.
int printPlan(const Queue& queue) {
    const Journal journal = Journal::open(journalPath(queue));
    std::printf("queue %s -> %s\n", queue.file.c_str(), queue.outputDir.c_str());
    std::printf("%-3s %-20s %8s %9s %10s %-12s  %s\n", "#", "job", "priority", "target", "time limit", "predicted", "scene");
    double total = 0;
    int broken = 0, i = 0;
    for (const JobSummary& s : summarize(queue, journal)) {
        std::string note;
        try {
            Scene::load(s.job->scene, s.job->defines);
        } catch (const std::exception& e) {
            note = "\n    will fail: " + std::string(e.what());
            ++broken;
        }
        const std::string predicted = s.upToDate() ? "done" : timeLeftText(s.timeLeft());
        if (!s.upToDate()) total += s.timeLeft().seconds;
        std::printf("%-3d %-20s %8d %9s %10s %-12s  %s%s\n", ++i, s.job->name.c_str(), s.job->priority,
                    s.settings.accuracy ? percentText(*s.settings.accuracy).c_str() : "-", seconds(s.settings.timeLimit).c_str(),
                    predicted.c_str(), s.job->scene.c_str(), note.c_str());
    }
    std::printf("predicted total: %s (~: from the cost model of an earlier run; <=: the time limit)\n", seconds(total).c_str());
    return broken ? kBatchSomeFailed : kBatchAllMet;
}

/// Why a job's render is not made its reference ("" when it is).
std::string whyNotPromoted(const JobSummary& s, bool acceptRegressions) {
    const JobRecord& r = s.record;
    if (!s.upToDate()) return "not rendered from its queue entry as it is now: run the batch first";
    if (!r.metTarget)
        return "stopped short of its target (" + percentText(r.estimatedError) + " for " + percentText(r.target.value_or(0)) + ")";
    std::error_code ec;
    const bool firstReference = !std::filesystem::exists(s.job->reference, ec) && !ec;
    if (acceptRegressions || firstReference) return "";
    const CheckResult check = checkAgainstReference(*s.job, s.files, r);
    if (check.passed()) return "";
    return (check.problem.empty() ? "REGRESSION: " : "") + checkText(check) + " (--accept-regressions promotes it)";
}

/// Copies the render's EXR and JSON onto the reference and its sidecar: both
/// are written whole (and flushed) beside their final names first, then
/// renamed, the JSON last. Throws std::runtime_error naming the file.
void promote(const JobSummary& s) {
    const std::vector<std::pair<std::string, std::string>> copies = {
        {s.files.exr, s.job->reference}, {s.files.json, withExtension(s.job->reference, ".json")}};
    std::filesystem::create_directories(std::filesystem::path(s.job->reference).parent_path());
    std::vector<std::string> staged;
    try {
        for (const auto& [from, to] : copies) {
            const auto bytes = readFileText(from);
            std::error_code ec;
            if (!bytes || bytes->size() != std::filesystem::file_size(from, ec) || ec)
                throw std::runtime_error("cannot read '" + from + "' whole");
            staged.push_back(to + ".tmp.promoted");
            writeTextFileAtomically(staged.back(), *bytes);
        }
    } catch (...) {
        std::error_code ignored;
        for (const std::string& file : staged) std::filesystem::remove(file, ignored);
        throw;
    }
    for (size_t i = 0; i < copies.size(); ++i) renameDurably(staged[i], copies[i].second);
}

}  // namespace

int updateReferences(const std::string& queueFile, const BatchOptions& options, bool acceptRegressions) {
    const Queue queue = loadQueue(queueFile, options);
    prepareOutputFolder(lockPath(queue));
    const BatchLock lock(lockPath(queue));  // no batch writes the renders meanwhile
    Journal journal = Journal::open(journalPath(queue));
    int withReference = 0, promoted = 0;
    for (const JobSummary& s : summarize(queue, journal)) {
        if (s.job->reference.empty()) continue;
        ++withReference;
        if (const std::string why = whyNotPromoted(s, acceptRegressions); !why.empty()) {
            std::printf("%-20s kept: %s\n", s.job->name.c_str(), why.c_str());
            continue;
        }
        try {
            promote(s);
        } catch (const std::exception& e) {
            std::printf("%-20s FAILED: %s\n", s.job->name.c_str(), e.what());
            continue;
        }
        ++promoted;
        journal[s.job->name].check.reset();  // it was against the old reference
        std::printf("%-20s promoted: %s -> %s (and its .json)\n", s.job->name.c_str(), s.files.exr.c_str(), s.job->reference.c_str());
    }
    if (promoted > 0) {
        journal.save();
        writeReport(queue, summarize(queue, journal));
    }
    std::printf("%d of %d references updated\n", promoted, withReference);
    return promoted == withReference ? kBatchAllMet : kBatchSomeFailed;
}

int runBatch(const std::string& queueFile, const BatchOptions& options) {
    const Queue queue = loadQueue(queueFile, options);
    if (options.dryRun) return printPlan(queue);
    if (queue.backend == "slurm" && (!options.junit.empty() || options.rerun))
        throw std::runtime_error("--junit and --rerun are the local backend's: on Slurm the command returns once the jobs are submitted");
    prepareOutputFolder(lockPath(queue));  // the output folder and its .spbpm, writable
    if (!options.junit.empty()) prepareOutputFolder(options.junit);
    const BatchLock lock(lockPath(queue));
    if (queue.backend == "slurm") return submitToSlurm(queue);
    removeStaleTemporaries(queue);
    installStopHandlers();
    BatchRun batch(queue, options);
    const int status = batch.run();
    std::printf("report: %s\n", (std::filesystem::path(queue.outputDir) / "report.html").c_str());
    if (stopSignal()) std::printf("stopped by signal %d: run the same command to resume\n", stopSignal());
    return status;
}

BatchStatus batchStatus(const std::string& queueFile, const BatchOptions& options) {
    const Queue queue = loadQueue(queueFile, options);
    const Journal journal = Journal::open(journalPath(queue));
    BatchStatus status;
    status.backend = queue.backend;
    const bool slurm = queue.backend == "slurm";
    status.running = slurm || batchRunning(queue);  // on Slurm, the tasks speak for themselves
    std::map<std::string, std::string> slurmStates;
    try {
        if (slurm) slurmStates = slurmView(queue, journal);
    } catch (const std::exception& e) {  // the journal's view is still worth showing
        status.slurmUnavailable = e.what();
    }
    for (const JobSummary& s : summarize(queue, journal)) {
        const JobRecord& r = s.record;
        JobStatusRow& row = status.jobs.emplace_back();
        row.job = s.job->name;
        row.state = toString(r.state);
        row.error = s.stats ? s.stats->estimatedError : INFINITY;
        row.target = s.settings.accuracy;
        if (s.stats) row.secondsUsed = s.stats->seconds;
        if (!s.upToDate() && r.state != JobState::Failed) {
            const TimeLeft left = s.timeLeft();
            row.secondsLeft = left.seconds;
            row.leftFromCostModel = left.fromCostModel;
        }
        row.note = r.state == JobState::Failed ? r.reason : r.state == JobState::Done ? r.stopReason : "";
        if (r.state == JobState::Done && !s.upToDate()) row.note = "queue entry changed: renders again";
        if (r.state == JobState::Running && !status.running) row.note = "stopped without a word (killed?): resumes on the next run";
        if (slurm) {
            const auto it = slurmStates.find(s.job->name);
            row.note = (it == slurmStates.end() ? std::string("-") : it->second) + (row.note.empty() ? "" : "; " + row.note);
        }
        row.output = s.files.exr;
        std::error_code ec;
        if (previewShown(r) && std::filesystem::exists(s.files.preview, ec)) row.preview = s.files.preview;
    }
    return status;
}

int printBatchStatus(const std::string& queueFile, const BatchOptions& options) {
    const BatchStatus status = batchStatus(queueFile, options);
    const bool slurm = status.backend == "slurm";
    if (!status.slurmUnavailable.empty()) std::printf("Slurm's view is not available: %s\n", status.slurmUnavailable.c_str());
    if (!slurm)
        std::printf("%s\n", status.running ? "a batch is running on this queue's output folder" : "no batch is running on this queue's output folder");
    std::printf("%-20s %-12s %9s %9s %10s %12s  %s\n", "job", "state", "error", "target", "time used", "time left",
                slurm ? "slurm; note" : "note");
    for (const JobStatusRow& row : status.jobs) {
        const std::string left = row.secondsLeft ? timeLeftText({*row.secondsLeft, row.leftFromCostModel}) : "-";
        std::printf("%-20s %-12s %9s %9s %10s %12s  %s\n", row.job.c_str(), row.state.c_str(), percentText(row.error).c_str(),
                    row.target ? percentText(*row.target).c_str() : "-", row.secondsUsed ? seconds(*row.secondsUsed).c_str() : "-",
                    left.c_str(), row.note.c_str());
    }
    for (const JobStatusRow& row : status.jobs)
        if (!row.preview.empty()) std::printf("preview of %s: %s (and .png)\n", row.job.c_str(), row.preview.c_str());
    return 0;
}

int runBatchTask(const std::string& queueFile, const BatchOptions& options, const std::string& job, int64_t task) {
    return runSlurmTask(loadQueue(queueFile, options), job, task);
}

int runBatchMerge(const std::string& queueFile, const BatchOptions& options, const std::string& job) {
    return runSlurmMerge(loadQueue(queueFile, options), job);
}

int cancelBatch(const std::string& queueFile, const BatchOptions& options) {
    return cancelOnSlurm(loadQueue(queueFile, options));
}

}  // namespace spbpm
