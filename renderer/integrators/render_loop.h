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

/// An empty film for the scene, whose error estimate models the bias of
/// settings.integrator (none for the path tracer).
FilmAccumulator makeFilm(const Scene& scene, const RenderSettings& settings);

/// Renders scene with settings into film; returns what happened. With a
/// reference image, every history point also records the true error against it.
RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const ProgressCallback& progress = {}, const FloatImage* reference = nullptr);

}  // namespace spbpm
