#include "jobs/job_summary.h"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include "output/atomic_file.h"
#include "scene/scene_file.h"
#include "output/cost_curve.h"
#include "output/stats_json.h"
#include "jobs/split_job.h"

namespace spbpm {

namespace {

std::optional<RenderStats> readStats(const std::string& path) {
    const auto text = readFileText(path);
    if (!text) return std::nullopt;
    try {
        return statsFromJson(*text);
    } catch (const std::exception&) {
        return std::nullopt;  // a record from another version: no history to predict from
    }
}

/// The job's settings without building its scene: the scene file's `render:`
/// block (when the file reads) under the queue's layers.
RenderSettings settingsOf(const Job& job) {
    RenderSettings base;
    try {
        const SceneNode scene = readSceneFile(job.scene, job.defines);
        if (auto render = scene.optionalChild("render")) base.read(*render);
    } catch (const std::exception&) {
        // The job will fail on this (a broken or unreadable scene); until then,
        // the queue's settings alone.
    }
    return job.settingsOver(base);
}

/// A split job's tasks' live statuses together (no error: that is the
/// combined film's, known once the tasks share or merge).
std::optional<RenderStats> taskStatuses(const Queue& queue, const Job& job) {
    std::optional<RenderStats> all;
    for (int64_t k = 0; k < job.split; ++k)
        if (auto task = readStats(JobFiles(queue, job, {k, job.split}).status)) {
            const bool first = !all;
            if (first) all.emplace();
            addTaskStats(*all, *task, first);
        }
    if (all) all->estimatedError = INFINITY;
    return all;
}

}  // namespace

/// The finished render's figures, from its NAME.json.
void recordFinished(JobRecord& r, const JobFiles& files, const RenderSettings& settings) {
    const auto text = readFileText(files.json);
    if (!text) throw std::runtime_error("'" + files.json + "' is missing");
    const RenderStats stats = statsFromJson(*text);
    r.state = JobState::Done;
    r.reason.clear();
    r.stopReason = stats.stopReason;
    r.target = settings.accuracy;
    r.metTarget = !settings.accuracy || stats.stopReason == "accuracy";
    r.estimatedError = stats.estimatedError;
    r.seconds = stats.seconds;
    r.iterations = stats.iterations;
    r.rays = stats.counts.totalRays();
}

std::string journalPath(const Queue& queue) { return (std::filesystem::path(queue.outputDir) / "journal.json").string(); }

bool JobSummary::upToDate() const {
    std::error_code ec;
    return record.state == JobState::Done && record.spec == spec && std::filesystem::exists(files.json, ec);
}

TimeLeft JobSummary::timeLeft() const {
    if (upToDate()) return {0, false};
    const double spent = stats ? stats->seconds : 0;
    const double untilLimit = std::max(0.0, settings.timeLimit - spent);
    if (stats && settings.accuracy) {
        if (auto curve = fitCostCurve(stats->history))
            return {std::clamp(curve->secondsFor(*settings.accuracy) - spent, 0.0, untilLimit), true};
    }
    if (stats && settings.iterations && stats->iterations > 0) {
        const double perIteration = stats->seconds / double(stats->iterations);
        return {std::min(untilLimit, perIteration * double(std::max<int64_t>(0, *settings.iterations - stats->iterations))), true};
    }
    return {untilLimit, false};
}

JobSummary summarize(const Queue& queue, const Journal& journal, const Job& job) {
    JobSummary s{&job, JobFiles(queue, job), {}, settingsOf(job), std::nullopt, job.specText()};
    if (const JobRecord* r = journal.find(job.name)) s.record = *r;
    if (s.record.state == JobState::Done) s.stats = readStats(s.files.json);
    else s.stats = job.split > 1 ? taskStatuses(queue, job) : readStats(s.files.status);
    if (!s.stats) s.stats = readStats(s.files.json);  // an earlier run's record, for the cost model
    return s;
}

std::vector<JobSummary> summarize(const Queue& queue, const Journal& journal) {
    std::vector<JobSummary> out;
    for (const Job& job : queue.jobs) out.push_back(summarize(queue, journal, job));
    return out;
}

}  // namespace spbpm
