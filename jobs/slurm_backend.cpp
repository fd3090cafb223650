#include "jobs/slurm_backend.h"
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <vector>
#include "core/hash.h"
#include "core/timer.h"
#include "jobs/job_process.h"
#include "jobs/job_summary.h"
#include "jobs/report.h"
#include "jobs/split_job.h"
#include "output/atomic_file.h"

extern char** environ;

namespace spbpm {

namespace {

/// Each lower priority level of the queue is this much nicer on Slurm (nice
/// values only go up for a user, so the highest level keeps 0).
constexpr int kNicePerLevel = 1000;

namespace fs = std::filesystem;

struct ProgramResult {
    int status;          // the exit status; 128 + N when killed by signal N
    std::string output;  // stdout and stderr together
};

/// Runs a Slurm command and waits for it.
ProgramResult runProgram(const std::vector<std::string>& argv) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot run ") + argv[0] + ": " + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid;
    const int error = ::posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    if (error != 0) {
        ::close(fds[0]);
        throw std::runtime_error("cannot run " + argv[0] + ": " + std::strerror(error) +
                                 (error == ENOENT ? " (is Slurm installed, and on the PATH?)" : ""));
    }
    std::string output;
    char chunk[4096];
    for (ssize_t n; (n = ::read(fds[0], chunk, sizeof chunk)) != 0;) {
        if (n > 0) output.append(chunk, size_t(n));
        else if (errno != EINTR) break;
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

std::string trimmed(std::string s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
    return s;
}

/// Runs a command that must succeed; returns what it printed.
std::string runOrThrow(const std::vector<std::string>& argv) {
    const ProgramResult r = runProgram(argv);
    if (r.status != 0) throw std::runtime_error(argv[0] + " failed (status " + std::to_string(r.status) + "): " + trimmed(r.output));
    return r.output;
}

/// The name of all the queue's Slurm jobs: the queue file's name and a hash of
/// its output folder (two queues of one name in two folders stay apart).
std::string slurmJobName(const Queue& queue) {
    char hash[16];
    std::snprintf(hash, sizeof hash, "%08x", unsigned(fnv1a(fs::weakly_canonical(queue.outputDir).string())));
    return "spbpm-" + fs::path(queue.file).stem().string() + "-" + hash;
}

std::string cancelledMarker(const Queue& queue) { return (fs::path(JobFiles::stateFolder(queue)) / "cancelled").string(); }

std::string shellQuoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// One row of squeue: an array task ("57_2") or a job ("58").
struct SlurmRow {
    std::string id, state;
    int restarts = 0;
};

/// The queue's jobs that Slurm knows now, finished ones included (for as long
/// as the cluster keeps them: MinJobAge).
std::vector<SlurmRow> squeueRows(const Queue& queue) {
    const std::string out = runOrThrow({"squeue", "--noheader", "--array", "--states=all", "--name=" + slurmJobName(queue),
                                        "--Format=JobArrayID:|,State:|,RestartCnt:|"});
    std::vector<SlurmRow> rows;
    size_t begin = 0;
    for (size_t eol; (eol = out.find('\n', begin)) != std::string::npos; begin = eol + 1) {
        const std::string line = out.substr(begin, eol - begin);
        const size_t a = line.find('|'), b = line.find('|', a + 1);
        if (a == std::string::npos || b == std::string::npos) continue;
        SlurmRow row{trimmed(line.substr(0, a)), trimmed(line.substr(a + 1, b - a - 1)), 0};
        row.restarts = std::atoi(line.c_str() + b + 1);
        for (char& c : row.state) c = char(std::tolower(static_cast<unsigned char>(c)));
        rows.push_back(row);
    }
    return rows;
}

bool active(const SlurmRow& row) {
    return row.state == "pending" || row.state == "running" || row.state == "configuring" || row.state == "completing" ||
           row.state == "requeued" || row.state == "suspended" || row.state == "resizing";
}

std::string stateText(const SlurmRow& row) { return row.state == "pending" && row.restarts > 0 ? "requeued" : row.state; }

/// The journal and the report, under the journal's lock: tasks on every node
/// update them.
void updateJournal(const Queue& queue, const std::function<void(Journal&)>& change) {
    Journal::update(journalPath(queue), [&](Journal& journal) {
        change(journal);
        try {
            writeReport(queue, summarize(queue, journal));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "spbpm: warning: no report: %s\n", e.what());
        }
    });
}

/// The journal key of a split job's task's own record (the job's record is the merged render's).
std::string taskKey(const Job& job, int64_t task) { return job.name + ".task-" + std::to_string(task); }

/// sbatch's options for every job of the queue.
std::vector<std::string> sbatchOptions(const Queue& queue, bool withCpus) {
    std::vector<std::string> args = {"sbatch", "--parsable", "--requeue", "--open-mode=append", "--job-name=" + slurmJobName(queue)};
    const SlurmOptions& s = queue.slurm;
    if (!s.partition.empty()) args.push_back("--partition=" + s.partition);
    if (!s.account.empty()) args.push_back("--account=" + s.account);
    if (!s.time.empty()) args.push_back("--time=" + s.time);
    if (withCpus && s.cpusPerTask > 0) args.push_back("--cpus-per-task=" + std::to_string(s.cpusPerTask));
    args.insert(args.end(), s.extraArgs.begin(), s.extraArgs.end());
    return args;
}

/// Submits a batch script; returns its job ID.
std::string sbatch(std::vector<std::string> args, const std::string& script) {
    args.push_back(script);
    std::string id = trimmed(runOrThrow(args));
    id = id.substr(0, id.find(';'));  // "57;cluster" on a federation
    if (id.empty() || !std::all_of(id.begin(), id.end(), ::isdigit)) throw std::runtime_error("sbatch said '" + id + "', not a job ID");
    return id;
}

/// Writes the batch script `name` of the queue; every line of body runs spbpm on the node.
std::string writeScript(const Queue& queue, const std::string& name, const std::string& comment, const std::string& body) {
    const fs::path folder = fs::path(JobFiles::stateFolder(queue)) / "slurm";
    fs::create_directories(folder);
    const std::string path = (folder / (name + ".sh")).string();
    writeTextFileAtomically(path, "#!/bin/bash\n# " + comment + " (written by spbpm batch --backend slurm)\n" + body);
    return path;
}

/// The command a batch script runs: this spbpm (the nodes must see it at the same path).
std::string spbpmCommand(const Queue& queue, const std::string& subcommand) {
    return "exec " + shellQuoted(fs::read_symlink("/proc/self/exe").string()) + " batch " + subcommand + " " +
           shellQuoted(queue.file) + " --output-dir " + shellQuoted(queue.outputDir);
}

class Submission {
public:
    explicit Submission(const Queue& queue) : queue_(queue) {}

    /// One array for the jobs of one priority level, a task each.
    void submitLevel(const std::vector<const JobSummary*>& jobs, int level) {
        std::string names;
        for (const JobSummary* s : jobs) names += " " + shellQuoted(s->job->name);
        const std::string script = writeScript(queue_, "priority-" + std::to_string(jobs[0]->job->priority),
                                               "the jobs of priority " + std::to_string(jobs[0]->job->priority) + ", one per array task",
                                               "jobs=(" + names.substr(1) + ")\n" + spbpmCommand(queue_, "task") +
                                                   " --job \"${jobs[$SLURM_ARRAY_TASK_ID]}\"\n");
        const std::string id = sbatch(arrayOptions(int64_t(jobs.size()), level), script);
        for (size_t i = 0; i < jobs.size(); ++i) record(*jobs[i], id + "_" + std::to_string(i), "");
        std::printf("submitted array %s: %zu job%s of priority %d\n", id.c_str(), jobs.size(), jobs.size() > 1 ? "s" : "",
                    jobs[0]->job->priority);
    }

    /// A split job: an array of its tasks, and a merge that waits for them all.
    void submitSplit(const JobSummary& s, int level) {
        const Job& job = *s.job;
        const std::string tasks = writeScript(queue_, job.name + ".tasks", "the " + std::to_string(job.split) + " tasks of " + job.name,
                                              spbpmCommand(queue_, "task") + " --job " + shellQuoted(job.name) +
                                                  " --task \"$SLURM_ARRAY_TASK_ID\"\n");
        const std::string id = sbatch(arrayOptions(job.split, level), tasks);
        const std::string merge = writeScript(queue_, job.name + ".merge", "the merge of " + job.name,
                                              spbpmCommand(queue_, "merge") + " --job " + shellQuoted(job.name) + "\n");
        std::vector<std::string> options = sbatchOptions(queue_, false);
        options.push_back("--dependency=afterany:" + id);
        options.push_back("--output=" + (fs::path(queue_.outputDir) / "slurm-%j.log").string());
        const std::string mergeId = sbatch(options, merge);
        record(s, id, mergeId);
        std::printf("submitted array %s: %s in %d tasks, and its merge %s\n", id.c_str(), job.name.c_str(), job.split, mergeId.c_str());
    }

private:
    std::vector<std::string> arrayOptions(int64_t tasks, int level) const {
        std::vector<std::string> options = sbatchOptions(queue_, true);
        options.push_back("--array=0-" + std::to_string(tasks - 1));
        if (level > 0) options.push_back("--nice=" + std::to_string(level * kNicePerLevel));
        options.push_back("--output=" + (fs::path(queue_.outputDir) / "slurm-%A_%a.log").string());
        return options;
    }

    /// The job is on Slurm now: its records start afresh, with a fresh count of retries.
    void record(const JobSummary& s, const std::string& id, const std::string& mergeId) const {
        updateJournal(queue_, [&](Journal& journal) {
            JobRecord& r = journal[s.job->name];
            if (r.state != JobState::Interrupted) r.state = JobState::Pending;
            r.spec = s.spec;
            r.reason.clear();
            r.failures = 0;
            r.slurmJob = id;
            r.slurmMerge = mergeId;
            if (s.job->split > 1)
                for (int64_t k = 0; k < s.job->split; ++k) journal[taskKey(*s.job, k)] = {};
        });
    }

    const Queue& queue_;
};

const Job& jobNamed(const Queue& queue, const std::string& name) {
    const Job* job = queue.find(name);
    if (!job) throw std::runtime_error("the queue '" + queue.file + "' has no job named '" + name + "'");
    return *job;
}

/// Puts this task back in Slurm's queue; it resumes from its checkpoint when it runs again.
void requeueSelf() {
    const char* id = std::getenv("SLURM_JOB_ID");
    if (!id) throw std::runtime_error("not in a Slurm job (no SLURM_JOB_ID): cannot requeue");
    runOrThrow({"scontrol", "requeue", id});
}

}  // namespace

int submitToSlurm(const Queue& relative) {
    Queue queue = relative;  // the nodes start elsewhere: the scripts name the queue file's absolute path
    queue.file = fs::absolute(queue.file).string();
    std::vector<std::string> onSlurm;
    for (const SlurmRow& row : squeueRows(queue))
        if (active(row)) onSlurm.push_back(row.id + " " + stateText(row));
    if (!onSlurm.empty()) {
        std::string list;
        for (const std::string& s : onSlurm) list += (list.empty() ? "" : ", ") + s;
        throw std::runtime_error("the queue's jobs are still on Slurm (" + list +
                                 "): wait for them to end, or stop them with `spbpm batch cancel`");
    }
    std::error_code ignored;
    fs::remove(cancelledMarker(queue), ignored);
    const std::vector<JobSummary> summaries = summarize(queue, Journal::open(journalPath(queue)));
    // Priority levels, highest first (the queue's order): each lower one nicer.
    std::vector<std::vector<const JobSummary*>> levels;
    for (const JobSummary& s : summaries) {
        if (s.upToDate()) continue;
        if (levels.empty() || levels.back()[0]->job->priority != s.job->priority) levels.emplace_back();
        levels.back().push_back(&s);
    }
    if (levels.empty()) {
        std::printf("every job of the queue is done\n");
        return kBatchAllMet;
    }
    Submission submission(queue);
    for (size_t level = 0; level < levels.size(); ++level) {
        std::vector<const JobSummary*> unsplit;
        for (const JobSummary* s : levels[level]) {
            if (s->job->split > 1) submission.submitSplit(*s, int(level));
            else unsplit.push_back(s);
        }
        if (!unsplit.empty()) submission.submitLevel(unsplit, int(level));
    }
    std::printf("follow it with: spbpm batch status %s --output-dir %s\n", queue.file.c_str(), queue.outputDir.c_str());
    return kBatchAllMet;
}

int runSlurmTask(const Queue& queue, const std::string& jobName, int64_t task) {
    const Job& job = jobNamed(queue, jobName);
    if (task < 0 || task >= job.split)
        throw std::runtime_error("job '" + job.name + "' has " + std::to_string(job.split) + " task(s), not a task " + std::to_string(task));
    const bool split = job.split > 1;
    const IterationSlice slice = split ? IterationSlice{task, job.split} : IterationSlice{};
    const std::string key = split ? taskKey(job, task) : job.name;
    installStopHandlers();
    int attempt = 0;
    updateJournal(queue, [&](Journal& journal) {
        JobRecord& r = journal[key];
        r.state = JobState::Running;
        attempt = ++r.attempts;
        r.started = localTimeNow();
        JobRecord& whole = journal[job.name];
        if (split && whole.state != JobState::Failed) {
            if (whole.state != JobState::Running) whole.started = r.started;
            whole.state = JobState::Running;
        }
    });
    std::printf("[%s] %s%s, attempt %d\n", localTimeNow().c_str(), job.name.c_str(), split ? (", " + slice.text()).c_str() : "", attempt);
    std::fflush(stdout);
    const JobOutcome outcome = runJobProcess(queue, job, attempt, slice);

    bool requeue = false, failed = false;
    updateJournal(queue, [&](Journal& journal) {
        JobRecord& r = journal[key];
        r.ended = localTimeNow();
        auto fail = [&](const std::string& reason) {
            failed = true;
            r.state = JobState::Failed;
            r.reason = reason;
            if (!split) return;
            JobRecord& whole = journal[job.name];
            whole.state = JobState::Failed;
            whole.reason = slice.text() + ": " + reason;
        };
        switch (outcome.kind) {
            case JobOutcome::Finished:
                if (split) r.state = JobState::Done;
                else try {
                    recordFinished(r, JobFiles(queue, job), summarize(queue, journal, job).settings);
                } catch (const std::exception& e) {
                    fail(std::string("its record cannot be read: ") + e.what());
                }
                break;
            case JobOutcome::InputError: fail(outcome.reason); break;
            case JobOutcome::Interrupted:
                r.state = JobState::Interrupted;
                requeue = !fs::exists(cancelledMarker(queue));
                r.reason = requeue ? "stopped by a signal (scancel, preemption or its wall time): requeued, resumes from its checkpoint"
                                   : "cancelled (spbpm batch cancel): resumes from its checkpoint at the next submission";
                break;
            case JobOutcome::Crashed:
            case JobOutcome::Failed:
                if (++r.failures <= job.retries) {
                    r.state = JobState::Interrupted;
                    r.reason = "attempt " + std::to_string(attempt) + ": " + outcome.reason + "; requeued";
                    requeue = true;
                } else {
                    fail(outcome.reason);
                }
                break;
        }
    });
    std::printf("[%s] %s\n", localTimeNow().c_str(), failed ? ("failed: " + outcome.reason).c_str() : requeue ? "requeued" : "ended");
    std::fflush(stdout);
    if (requeue) requeueSelf();
    return failed ? 1 : 0;
}

int runSlurmMerge(const Queue& queue, const std::string& jobName) {
    const Job& job = jobNamed(queue, jobName);
    Timer clock;
    std::string failure;
    {
        const Journal journal = Journal::open(journalPath(queue));
        const JobRecord* whole = journal.find(job.name);
        if (whole && whole->state == JobState::Failed) failure = whole->reason;
    }
    if (failure.empty()) {
        try {
            mergeSplitJob(queue, job);
        } catch (const std::exception& e) {
            failure = e.what();
        }
    }
    updateJournal(queue, [&](Journal& journal) {
        JobRecord& r = journal[job.name];
        r.ended = localTimeNow();
        if (failure.empty()) {
            try {
                recordFinished(r, JobFiles(queue, job), summarize(queue, journal, job).settings);
                return;
            } catch (const std::exception& e) {
                failure = std::string("its record cannot be read: ") + e.what();
            }
        }
        r.state = JobState::Failed;
        r.reason = failure;
    });
    if (!failure.empty()) {
        std::printf("[%s] %s: not merged: %s\n", localTimeNow().c_str(), job.name.c_str(), failure.c_str());
        return 1;
    }
    std::printf("[%s] %s: merged %d tasks in %.2f s\n", localTimeNow().c_str(), job.name.c_str(), job.split, clock.seconds());
    return 0;
}

int cancelOnSlurm(const Queue& queue) {
    writeTextFileAtomically(cancelledMarker(queue), localTimeNow() + "\n");
    runOrThrow({"scancel", "--name=" + slurmJobName(queue)});
    std::printf("cancelled the queue's Slurm jobs; running tasks checkpoint first. Submit again to resume.\n");
    return 0;
}

std::map<std::string, std::string> slurmView(const Queue& queue, const Journal& journal) {
    const std::vector<SlurmRow> rows = squeueRows(queue);
    std::map<std::string, std::string> view;
    for (const Job& job : queue.jobs) {
        const JobRecord* r = journal.find(job.name);
        if (!r || r->slurmJob.empty()) continue;
        std::map<std::string, int> taskStates;
        std::string text;
        for (const SlurmRow& row : rows) {
            if (row.id == r->slurmJob) text = stateText(row);
            else if (row.id.rfind(r->slurmJob + "_", 0) == 0) ++taskStates[stateText(row)];
            else if (row.id == r->slurmMerge) text = "merge " + stateText(row);
        }
        std::string tasks;
        for (const auto& [state, n] : taskStates) tasks += (tasks.empty() ? "" : ", ") + std::to_string(n) + " " + state;
        if (!tasks.empty()) text = tasks + (text.empty() ? "" : "; " + text);
        if (!text.empty()) view[job.name] = text;
    }
    return view;
}

}  // namespace spbpm
