// The progressive render loop shared by every integrator: iterations until the
// time limit, the iteration count or the accuracy target is reached.
#pragma once
#include <functional>
#include "integrators/common/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "scene/scene.h"

namespace spbpm {

/// Called about twice a second with the state so far.
using ProgressCallback = std::function<void(const RenderStats&)>;

/// Renders scene with settings into film; returns what happened.
RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const ProgressCallback& progress = {});

}  // namespace spbpm
