// The progressive render loop shared by every integrator: iterations until the
// time limit, the iteration count or the accuracy target is reached.
#pragma once
#include <functional>
#include <memory>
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
    /// Polled before every phase (about a second): true stops the render, with
    /// stop reason "interrupted" (a signal, or the caller, asked it to stop).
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

/// When a run of a render stops: at the first of these it reaches.
struct StoppingRule {
    double timeLimit = 600;              // seconds, counting every run of the render (infinite: none)
    std::optional<int64_t> iterations;   // the film's iterations
    std::optional<double> accuracy;      // the estimated error
    static StoppingRule of(const TraceSettings& settings) {
        return {settings.timeLimit, settings.iterations, settings.accuracy};
    }
};

/// A render that may run in several goes: its integrator is made once (SPBPM's
/// pilots run then, and their time is the render's), then each run() renders
/// phases into the film until its stopping rule. Runs add up as one render
/// would: each iteration's random numbers and radius depend on its index only.
class ProgressiveRender {
public:
    /// To resume a render, pass the film and the stats of a checkpoint: it goes
    /// on from film.iterations(), and the time limit counts the seconds already spent.
    ProgressiveRender(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film, RenderStats resumed = {});
    ~ProgressiveRender();
    ProgressiveRender(const ProgressiveRender&) = delete;
    ProgressiveRender& operator=(const ProgressiveRender&) = delete;

    /// Renders until `stop` or a hook ends the run; returns the stats so far,
    /// with the run's stop reason and a last history point.
    const RenderStats& run(const StoppingRule& stop, const RenderHooks& hooks = {});
    const RenderStats& stats() const { return stats_; }

private:
    FilmAccumulator& film_;
    const int threads_;
    RenderSettings effective_;  // the settings, less the effects the scene cannot produce: the integrator holds them
    std::unique_ptr<Integrator> integrator_;
    RenderStats stats_;
    double secondsPerIteration_ = 0;  // measured by the last phase (0 before the first)
    double pilotSeconds_ = 0;         // making the integrator took, until the first run counts it
};

/// Renders scene with settings into film, in one run to the settings' limits;
/// returns what happened (resumed: as for ProgressiveRender).
RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const RenderHooks& hooks = {}, RenderStats resumed = {});

}  // namespace spbpm
