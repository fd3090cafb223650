// A split job seen whole. Its K tasks (on as many Slurm nodes) each render one
// IterationSlice of the iterations and keep their state in a checkpoint in the
// shared output folder; combined, the checkpoints are the film that one render
// of every iteration would hold: same radii, same random numbers, so the bias
// shrinks with the total number of iterations.
#pragma once
#include <string>
#include <vector>
#include "film/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "jobs/queue.h"
#include "scene/scene.h"

namespace spbpm {

struct CombinedTasks {
    FilmAccumulator film;
    /// All tasks together: their iterations, rays and busy time summed; seconds
    /// is the longest task's (they run side by side); no history.
    RenderStats stats;
    std::vector<std::string> problems;  // per task without a usable checkpoint, why
};

/// Adds one task's figures to those of the tasks before it (first: the first
/// task): iterations, rays and busy time summed, seconds the longest task's.
void addTaskStats(RenderStats& all, const RenderStats& task, bool first);

/// The job's tasks' checkpoints as they are now, combined; `settings` are the
/// job's (for the whole render).
CombinedTasks combineTasks(const Queue& queue, const Job& job, const Scene& scene, const RenderSettings& settings);

/// The merge of a split job, once its tasks have ended: combines them, writes
/// NAME.exr, .png and .json as a render of one machine would, and returns the
/// figures. Throws std::runtime_error when a task left no usable checkpoint.
RenderStats mergeSplitJob(const Queue& queue, const Job& job);

}  // namespace spbpm
