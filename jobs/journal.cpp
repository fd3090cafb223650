#include "jobs/journal.h"
#include "output/progress_line.h"
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include "output/atomic_file.h"
#include "output/json_number.h"

namespace spbpm {

namespace {

constexpr const char* kStates[] = {"pending", "running", "interrupted", "done", "failed"};

JobState stateFrom(const std::string& name) {
    for (int i = 0; i < 5; ++i)
        if (name == kStates[i]) return JobState(i);
    throw std::runtime_error("unknown job state '" + name + "'");
}

nlohmann::json toJson(const JobRecord& r) {
    nlohmann::json j = {{"state", toString(r.state)}, {"attempts", r.attempts}, {"reason", r.reason},
                        {"spec", r.spec}, {"started", r.started}, {"ended", r.ended},
                        {"stop_reason", r.stopReason}, {"met_target", r.metTarget},
                        {"estimated_error", numberOrNull(r.estimatedError)},
                        {"seconds", r.seconds}, {"iterations", r.iterations}, {"rays", r.rays}};
    j["target"] = r.target ? nlohmann::json(*r.target) : nlohmann::json();
    if (!r.slurmJob.empty()) j["slurm_job"] = r.slurmJob;
    if (!r.slurmMerge.empty()) j["slurm_merge"] = r.slurmMerge;
    if (r.failures) j["failures"] = r.failures;
    if (r.check) j["check"] = checkJson(*r.check);
    return j;
}

JobRecord recordFrom(const nlohmann::json& j) {
    JobRecord r;
    r.state = stateFrom(j.at("state"));
    r.attempts = j.at("attempts");
    r.reason = j.at("reason");
    r.spec = j.at("spec");
    r.started = j.at("started");
    r.ended = j.at("ended");
    r.stopReason = j.at("stop_reason");
    r.metTarget = j.at("met_target");
    r.estimatedError = numberOrInfinity(j.at("estimated_error"));
    r.seconds = j.at("seconds");
    r.iterations = j.at("iterations");
    r.rays = j.at("rays");
    if (!j.at("target").is_null()) r.target = j["target"].get<double>();
    r.slurmJob = j.value("slurm_job", "");
    r.slurmMerge = j.value("slurm_merge", "");
    r.failures = j.value("failures", 0);
    if (j.contains("check")) r.check = checkFromJson(j["check"]);
    return r;
}

}  // namespace

const char* toString(JobState state) { return kStates[int(state)]; }

Journal Journal::open(const std::string& path) {
    Journal journal;
    journal.path_ = path;
    std::ifstream in(path);
    if (!in) return journal;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        for (const auto& [name, record] : j.at("jobs").items()) journal.records_[name] = recordFrom(record);
    } catch (const std::exception& e) {
        // Written atomically, a journal is unreadable only if edited by hand or
        // damaged on disk: keep it for the user (save() sets it aside), and start afresh.
        journal.records_.clear();
        journal.unreadable_ = true;
        journal.warning_ = "the journal '" + path + "' cannot be read (" + e.what() + "); it is kept as '" + path +
                           ".unreadable' and every job starts afresh (from its checkpoint, where it has one)";
    }
    return journal;
}

nlohmann::json checkJson(const CheckResult& c) {
    nlohmann::json j = {{"error", numberOrNull(c.error)}, {"tolerance", numberOrNull(c.tolerance)}, {"passed", c.passed()}};
    if (!c.problem.empty()) j["problem"] = c.problem;
    return j;
}

CheckResult checkFromJson(const nlohmann::json& j) {
    return {numberOrInfinity(j.at("error")), numberOrInfinity(j.at("tolerance")), j.value("problem", "")};
}

std::string checkText(const CheckResult& c) {
    if (!c.problem.empty()) return "cannot compare: " + c.problem;
    return percentText(c.error) + " against the reference, at most " + percentText(c.tolerance);
}

std::string verdictOf(const JobRecord& r) {
    if (r.state != JobState::Done) return toString(r.state);
    if (r.check && !r.check->passed()) return "regression";
    return r.metTarget ? "met" : "short";
}

const JobRecord* Journal::find(const std::string& job) const {
    auto it = records_.find(job);
    return it == records_.end() ? nullptr : &it->second;
}

void Journal::save() {
    if (unreadable_) {
        std::error_code ignored;
        std::filesystem::rename(path_, path_ + ".unreadable", ignored);
        unreadable_ = false;
    }
    nlohmann::json jobs = nlohmann::json::object();
    for (const auto& [name, record] : records_) jobs[name] = toJson(record);
    const std::string text = nlohmann::json({{"version", 1}, {"jobs", jobs}}).dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    writeTextFileAtomically(path_, text);
}

void Journal::update(const std::string& path, const std::function<void(Journal&)>& change) {
    const std::string lockPath = path + ".lock";
    const int fd = ::open(lockPath.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error("cannot create '" + lockPath + "': " + std::strerror(errno));
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
    }
    try {
        Journal journal = open(path);
        change(journal);
        journal.save();
    } catch (...) {
        ::close(fd);
        throw;
    }
    ::close(fd);  // and with it the lock
}

}  // namespace spbpm
