#include "jobs/split_job.h"
#include <algorithm>
#include "integrators/render_loop.h"
#include "jobs/job_process.h"
#include "output/checkpoint.h"
#include "output/render_outputs.h"
#include "film/error_estimate.h"

namespace spbpm {

void addTaskStats(RenderStats& all, const RenderStats& task, bool first) {
    if (first) {
        all = task;
        all.history.clear();
        return;
    }
    all.iterations += task.iterations;
    all.threads += task.threads;
    all.seconds = std::max(all.seconds, task.seconds);
    all.counts += task.counts;
    all.time += task.time;
}

namespace {

/// Why the merged render ended: at its target when the combined estimate
/// meets it; at the iteration count when the tasks traced every iteration of
/// it; else at the time limit.
std::string mergedStopReason(const RenderSettings& settings, const RenderStats& all) {
    if (settings.accuracy && all.estimatedError <= *settings.accuracy) return "accuracy";
    return settings.iterations && all.iterations >= *settings.iterations ? "iterations" : "time_limit";
}

}  // namespace

CombinedTasks combineTasks(const Queue& queue, const Job& job, const Scene& scene, const RenderSettings& settings) {
    CombinedTasks all{makeFilm(scene, settings), {}, {}};
    bool first = true;
    for (int64_t k = 0; k < job.split; ++k) {
        RenderSettings task = settings;
        task.slice = {k, job.split};
        FilmAccumulator film = makeFilm(scene, task);
        const JobFiles files(queue, job, task.slice);
        const std::string fingerprint = estimatorFingerprint(job.scene, scene.film.width, scene.film.height, task);
        try {
            const auto stats = readCheckpoint(files.checkpoint, fingerprint, film);
            if (!stats) {
                all.problems.push_back(task.slice.text() + ": no checkpoint yet");
                continue;
            }
            all.film.combine(film);
            addTaskStats(all.stats, *stats, first);
            first = false;
        } catch (const CheckpointError& e) {
            all.problems.push_back(task.slice.text() + ": " + e.what());
        }
    }
    all.stats.iterations = all.film.iterations();
    return all;
}

RenderStats mergeSplitJob(const Queue& queue, const Job& job) {
    const std::string started = utcNow();  // the merge's (each task's process has its own)
    const auto scene = Scene::load(job.scene, job.defines);
    const RenderSettings settings = job.settingsOver(RenderSettings::ofScene(*scene));
    CombinedTasks all = combineTasks(queue, job, *scene, settings);
    if (!all.problems.empty()) {
        std::string why;
        for (const std::string& p : all.problems) why += (why.empty() ? "" : "; ") + p;
        throw std::runtime_error("cannot merge: " + why);
    }
    RenderStats& stats = all.stats;
    stats.estimatedError = estimatedError(all.film);
    stats.stopReason = mergedStopReason(settings, stats);
    stats.history.push_back({stats.seconds, stats.iterations, stats.counts.forwardRays, stats.counts.backwardPaths,
                             stats.estimatedError});
    writeRenderOutputs(JobFiles(queue, job).exr, all.film, stats, provenanceOf(*scene, job.scene, job.defines, settings, started), job.outputs);
    return stats;
}

}  // namespace spbpm
