#include "jobs/job_process.h"
#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <cstdarg>
#include <cstring>
#include <filesystem>
#include "integrators/render_loop.h"
#include "core/timer.h"
#include "output/checkpoint.h"
#include "output/live_preview.h"
#include "output/progress_line.h"
#include "output/provenance.h"
#include "output/stats_json.h"
#include "output/atomic_file.h"
#include "jobs/journal.h"
#include "jobs/split_job.h"
#include "scene/effect_analysis.h"
#include "scene/scene.h"
#include "film/error_estimate.h"

namespace spbpm {

namespace {

// Exit statuses of a job's process (any other status, or a signal, is a crash).
constexpr int kExitFinished = 0, kExitInputError = 10, kExitFailed = 11, kExitInterrupted = 12;
constexpr double kStatusInterval = 10;  // seconds between status rewrites and log lines
/// A job still running this long past its time limit (and this share of it) is
/// taken for hung and killed: rendering stops at the limit, so only a fault
/// keeps it going.
constexpr double kHangGraceSeconds = 120, kHangGraceShare = 0.25;

volatile std::sig_atomic_t gStopSignal = 0;
volatile pid_t gChild = 0;  // the running job's process, in the batch

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};  // Ctrl-C, kill, a dropped terminal
/// A job asked to stop that is still running this long after is killed.
constexpr double kStopGraceSeconds = 60;

void onStopSignal(int sig) {
    const int savedErrno = errno;
    gStopSignal = sig;
    if (gChild > 0) ::kill(gChild, sig);
    errno = savedErrno;
}

/// Blocks (or unblocks) the stop signals: around reaping the job, so that a
/// signal cannot be passed on to a pid that was reused.
void blockStopSignals(bool block) {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kStopSignals) sigaddset(&set, sig);
    ::sigprocmask(block ? SIG_BLOCK : SIG_UNBLOCK, &set, nullptr);
}

/// The child's end of the pipe to the batch: one line per message.
class ParentChannel {
public:
    explicit ParentChannel(int fd) : fd_(fd) {}
    void send(const std::string& key, const std::string& value) const {
        std::string line = key + " " + value;
        for (char& c : line)
            if (c == '\n') c = ' ';
        line += '\n';
        [[maybe_unused]] ssize_t n = ::write(fd_, line.data(), line.size());
    }

private:
    int fd_;
};

/// A dated line in the job's log (the child's stderr).
void logLine(const char* format, ...) {
    char text[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    std::fprintf(stderr, "[%s] %s\n", localTimeNow().c_str(), text);
    std::fflush(stderr);
}

/// Checkpoints at the queue's interval, and the status file and a log line
/// more often: the batch's `status` reads the one, a person tailing the log the other.
class JobProgress {
public:
    /// checkTogether (for a split job's task): after each checkpoint, whether
    /// the tasks together meet the target.
    /// preview: the live preview's, written at each checkpoint too (a split
    /// job's task has none: its film holds a share of the iterations).
    JobProgress(const Job& job, const JobFiles& files, const std::string& fingerprint, std::optional<double> target,
                int terminal, double resumedSeconds, double checkpointInterval, std::function<bool()> checkTogether,
                LivePreview& preview)
        : job_(job), files_(files), fingerprint_(fingerprint), target_(target), terminal_(terminal),
          checkpointInterval_(checkpointInterval), checkTogether_(std::move(checkTogether)), preview_(preview),
          lastCheckpoint_(resumedSeconds), lastStatus_(resumedSeconds) {}

    void phaseDone(const RenderStats& stats, const FilmAccumulator& film) {
        // After a failed write, try again at the next phase rather than an interval later.
        const bool checkpointed = stats.seconds - lastCheckpoint_ >= checkpointInterval_ && checkpoint(stats, film);
        if (checkpointed) {
            lastCheckpoint_ = stats.seconds;
            if (checkTogether_) targetMetTogether_ = checkTogether_();
        }
        preview_.phaseDone(stats, film, checkpointed);
        if (stats.seconds - lastStatus_ >= kStatusInterval) {
            writeStatus(stats);
            logLine("%s", progressLine(stats, target_).c_str());
            lastStatus_ = stats.seconds;
        }
    }
    bool targetMetTogether() const { return targetMetTogether_; }
    void show(const RenderStats& stats) const {
        if (terminal_ < 0) return;
        const std::string line = "\r" + job_.name + ": " + progressLine(stats, target_) + "   ";
        [[maybe_unused]] ssize_t n = ::write(terminal_, line.data(), line.size());
    }
    /// Returns false (and logs why) when the checkpoint could not be written.
    bool checkpoint(const RenderStats& stats, const FilmAccumulator& film) const {
        try {
            writeCheckpoint(files_.checkpoint, fingerprint_, stats, film);
            return true;
        } catch (const std::exception& e) {
            logLine("warning: no checkpoint: %s", e.what());
            return false;
        }
    }
    void writeStatus(const RenderStats& stats) const {
        try {
            writeTextFileAtomically(files_.status, statsToJson(stats, job_.scene));
        } catch (const std::exception& e) {
            logLine("warning: no status file: %s", e.what());
        }
    }

private:
    const Job& job_;
    const JobFiles& files_;
    const std::string& fingerprint_;
    std::optional<double> target_;
    int terminal_;
    double checkpointInterval_;
    std::function<bool()> checkTogether_;
    LivePreview& preview_;
    bool targetMetTogether_ = false;
    double lastCheckpoint_, lastStatus_;
};

/// A split job's task's test of the target: its checkpoint and the other
/// tasks' (as far as they have got), combined, against the accuracy target.
std::function<bool()> targetTestTogether(const Queue& queue, const Job& job, const Scene& scene,
                                         const RenderSettings& whole) {
    if (!whole.accuracy) return {};
    return [&queue, &job, &scene, whole] {
        const CombinedTasks all = combineTasks(queue, job, scene, whole);
        const double error = estimatedError(all.film);
        logLine("together: error %s over %lld iterations of %lld tasks", percentText(error).c_str(),
                (long long)all.film.iterations(), (long long)(job.split - int64_t(all.problems.size())));
        return error <= *whole.accuracy;
    };
}

/// Everything the job's process does; returns its exit status.
int renderJob(const Queue& queue, const Job& job, const JobFiles& files, const ParentChannel& parent, int terminal,
              const IterationSlice& slice) {
    const std::string started = utcNow();
    std::unique_ptr<Scene> scene;
    RenderSettings whole, settings;
    Provenance provenance;
    try {
        scene = Scene::load(job.scene, job.defines);
        whole = settings = job.settingsOver(RenderSettings::ofScene(*scene));
        // The files hashed as they were loaded (a split job's merge has its own).
        if (slice.whole()) provenance = provenanceOf(*scene, job.scene, job.defines, settings, started);
    } catch (const std::exception& e) {
        parent.send("error", e.what());
        return kExitInputError;
    }
    settings.slice = slice;
    if (settings.iterations) settings.iterations = slice.share(*settings.iterations);
    parent.send("time_limit", std::to_string(settings.timeLimit));
    try {
        logLine("%s", describeEffects(analyzeEffects(*scene), settings.effects).c_str());
        FilmAccumulator film = makeFilm(*scene, settings);
        const std::string fingerprint = estimatorFingerprint(job.scene, scene->film.width, scene->film.height, settings);
        RenderStats resumed;
        try {
            if (auto stats = readCheckpoint(files.checkpoint, fingerprint, film)) {
                resumed = std::move(*stats);
                logLine("resuming from the checkpoint: iteration %lld, %.1f s rendered", (long long)film.iterations(),
                        resumed.seconds);
            }
        } catch (const CheckpointError& e) {
            logLine("%s: starting over", e.what());
        }
        const bool split = !slice.whole();
        LivePreview preview(files.exr, split ? 0 : queue.previewInterval, provenance, resumed.seconds,
                            [](const std::string& warning) { logLine("warning: %s", warning.c_str()); });
        JobProgress progress(job, files, fingerprint, settings.accuracy, terminal, resumed.seconds,
                             split ? std::min(queue.checkpointInterval, kSplitShareSeconds) : queue.checkpointInterval,
                             split ? targetTestTogether(queue, job, *scene, whole) : nullptr, preview);
        RenderHooks hooks;
        hooks.interrupted = [] { return gStopSignal != 0; };
        hooks.targetMetTogether = [&] { return progress.targetMetTogether(); };
        hooks.phaseDone = [&](const RenderStats& s, const FilmAccumulator& f) { progress.phaseDone(s, f); };
        hooks.progress = [&](const RenderStats& s) { progress.show(s); };
        RenderStats stats = renderProgressively(*scene, settings, film, hooks, std::move(resumed));
        if (terminal >= 0) [[maybe_unused]] ssize_t n = ::write(terminal, "\n", 1);
        logLine("%s", progressLine(stats, settings.accuracy).c_str());
        // The final state is kept too: a failed write below, or a tighter target
        // later, resumes from here rather than from scratch.
        const bool saved = progress.checkpoint(stats, film);
        progress.writeStatus(stats);
        if (stats.stopReason == "interrupted") {
            if (saved) preview.phaseDone(stats, film, true);  // what the checkpoint holds
            logLine("stopped by signal %d %s", int(gStopSignal), saved ? "after a checkpoint" : "WITHOUT a checkpoint");
            if (!saved) parent.send("error", "stopped by a signal, and its checkpoint could not be written");
            return kExitInterrupted;
        }
        if (split) {  // the merge writes the outputs, from every task's final checkpoint
            if (!saved) throw std::runtime_error("its final checkpoint, for the merge, could not be written");
            logLine("finished %s (%s)", slice.text().c_str(), stats.stopReason.c_str());
            return kExitFinished;
        }
        writeRenderOutputs(files.exr, film, stats, provenance, job.outputs);
        removePreview(files.exr);
        logLine("finished (%s); wrote %s", stats.stopReason.c_str(), files.json.c_str());
        return kExitFinished;
    } catch (const std::exception& e) {
        logLine("error: %s", e.what());
        parent.send("error", e.what());
        return kExitFailed;
    }
}

/// The child's side of the fork: signals, log, then the render.
[[noreturn]] void childMain(const Queue& queue, const Job& job, int attempt, const IterationSlice& slice, int writeFd) {
    const pid_t batch = ::getppid();
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a batch killed with -9 still stops its job, after a checkpoint
    if (::getppid() != batch) ::raise(SIGTERM);
    gChild = 0;
    for (int sig : kStopSignals) std::signal(sig, onStopSignal);
    blockStopSignals(false);
    std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit is a write error, not death
    std::signal(SIGPIPE, SIG_IGN);  // nor is a batch that is gone
    const int terminal = ::isatty(STDERR_FILENO) ? ::dup(STDERR_FILENO) : -1;
    const JobFiles files(queue, job, slice);
    const int log = ::open(files.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    ParentChannel parent(writeFd);
    if (log < 0) {
        parent.send("error", "cannot write the log '" + files.log + "': " + std::strerror(errno));
        ::_exit(kExitFailed);
    }
    ::dup2(log, STDERR_FILENO);
    ::dup2(log, STDOUT_FILENO);
    ::close(log);
    logLine("job %s%s, attempt %d: %s", job.name.c_str(), slice.whole() ? "" : (", " + slice.text()).c_str(), attempt,
            job.scene.c_str());
    int status = kExitFailed;
    try {
        status = renderJob(queue, job, files, parent, terminal, slice);
    } catch (...) {  // (out of memory while reporting an error): never unwind into the batch's code
    }
    std::fflush(nullptr);
    ::_exit(status);
}

/// The batch's side: reads the child's messages until it exits; returns its
/// wait status and its error message. It kills the child when it runs far past
/// its time limit (counted from when it has loaded its scene and said its limit),
/// or when it has not stopped kStopGraceSeconds after a stop signal.
int superviseChild(pid_t child, int readFd, std::string& error) {
    std::string buffer;
    double limit = -1;
    Timer sinceLimit, sinceStop;
    bool killed = false, stopping = false;
    auto kill = [&](std::string why) {
        error = std::move(why);
        ::kill(child, SIGKILL);
        killed = true;
    };
    for (bool open = true; open;) {
        pollfd p{readFd, POLLIN, 0};
        if (::poll(&p, 1, 1000) > 0) {
            char chunk[4096];
            const ssize_t n = ::read(readFd, chunk, sizeof chunk);
            if (n > 0) buffer.append(chunk, size_t(n));
            else if (n == 0 || errno != EINTR) open = false;
        }
        for (size_t eol; (eol = buffer.find('\n')) != std::string::npos; buffer.erase(0, eol + 1)) {
            const std::string line = buffer.substr(0, eol);
            if (line.rfind("time_limit ", 0) == 0) {
                limit = std::strtod(line.c_str() + 11, nullptr);
                sinceLimit.reset();
            } else if (line.rfind("error ", 0) == 0) {
                error = line.substr(6);
            }
        }
        if (stopSignal() && !stopping) {
            stopping = true;
            sinceStop.reset();
        }
        if (killed) continue;
        if (limit >= 0 && sinceLimit.seconds() > limit * (1 + kHangGraceShare) + kHangGraceSeconds)
            kill("still rendering " + std::to_string(int(sinceLimit.seconds())) + " s after it started, far past its time limit: killed as hung");
        else if (stopping && sinceStop.seconds() > kStopGraceSeconds)
            kill("did not stop within " + std::to_string(int(kStopGraceSeconds)) + " s of the signal: killed");
    }
    blockStopSignals(true);
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    gChild = 0;
    blockStopSignals(false);
    return status;
}

JobOutcome outcomeOf(int status, std::string error) {
    if (WIFSIGNALED(status))
        return {JobOutcome::Crashed, error.empty() ? std::string("the render crashed: ") + strsignal(WTERMSIG(status)) : error};
    switch (WEXITSTATUS(status)) {
        case kExitFinished: return {JobOutcome::Finished, ""};
        case kExitInputError: return {JobOutcome::InputError, error};
        case kExitFailed: return {JobOutcome::Failed, error};
        case kExitInterrupted: return {JobOutcome::Interrupted, error};
        default: return {JobOutcome::Crashed, "the render exited with status " + std::to_string(WEXITSTATUS(status))};
    }
}

}  // namespace

JobFiles::JobFiles(const Queue& queue, const Job& job, const IterationSlice& slice) {
    const std::filesystem::path out(queue.outputDir), state(stateFolder(queue));
    const std::string task = slice.whole() ? job.name : job.name + ".task-" + std::to_string(slice.task);
    exr = (out / (job.name + ".exr")).string();
    png = (out / (job.name + ".png")).string();
    preview = previewPath(exr);
    json = (out / (job.name + ".json")).string();
    log = (out / (task + ".log")).string();
    checkpoint = (state / (task + ".checkpoint")).string();
    status = (state / (task + ".status.json")).string();
}

std::string JobFiles::stateFolder(const Queue& queue) { return (std::filesystem::path(queue.outputDir) / ".spbpm").string(); }

int stopSignal() { return gStopSignal; }

void installStopHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (int sig : kStopSignals) ::sigaction(sig, &action, nullptr);
    std::signal(SIGXFSZ, SIG_IGN);
}

JobOutcome runJobProcess(const Queue& queue, const Job& job, int attempt, const IterationSlice& slice) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return {JobOutcome::Failed, std::string("cannot start the job: ") + std::strerror(errno)};
    std::fflush(nullptr);
    const pid_t child = ::fork();
    if (child < 0) {
        ::close(fds[0]);
        ::close(fds[1]);
        return {JobOutcome::Failed, std::string("cannot start the job: ") + std::strerror(errno)};
    }
    if (child == 0) {
        ::close(fds[0]);
        childMain(queue, job, attempt, slice, fds[1]);
    }
    ::close(fds[1]);
    gChild = child;
    if (gStopSignal) ::kill(child, gStopSignal);  // a signal that came just before the fork
    std::string error;
    const int status = superviseChild(child, fds[0], error);
    ::close(fds[0]);
    return outcomeOf(status, error);
}

}  // namespace spbpm
