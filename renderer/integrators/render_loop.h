// The progressive render loop shared by every integrator: iterations until the
// time limit, the iteration count or the accuracy target is reached.
#pragma once
#include <functional>
#include "film/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "integrators/registry.h"
#include "integrators/render_settings.h"
#include "scene/scene.h"

namespace spbpm {

/// Called about twice a second with the state so far.
using ProgressCallback = std::function<void(const RenderStats&)>;

/// What a caller may watch and steer while a render runs; every member is optional.
struct RenderHooks {
    ProgressCallback progress;
    /// Polled after every phase (about a second): true stops the render, with
    /// stop reason "interrupted" (a signal asked the render to stop).
    std::function<bool()> interrupted;
    /// Polled after every phase: true stops the render with stop reason
    /// "accuracy", the target being met by this render's film with others (the
    /// tasks of a split job, together).
    std::function<bool()> targetMetTogether;
    /// Called after every phase with the state so far, while the film holds
    /// whole iterations only: the moment to checkpoint.
    std::function<void(const RenderStats&, const FilmAccumulator&)> phaseDone;
    /// With a reference image, every history point also records the true error against it.
    const FloatImage* reference = nullptr;
};

/// Renders scene with settings into film; returns what happened. To resume a
/// render, pass the film and the stats of a checkpoint: the render goes on from
/// film.iterations() (each iteration's random numbers and radius depend on its
/// index only, so the resumed image is the one an uninterrupted run makes), and
/// the time limit counts the seconds already spent.
RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const RenderHooks& hooks = {}, RenderStats resumed = {});

}  // namespace spbpm
