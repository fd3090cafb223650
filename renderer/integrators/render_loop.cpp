#include "integrators/render_loop.h"
#include <tbb/global_control.h>
#include <algorithm>
#include "core/timer.h"
#include "film/accuracy.h"
#include "integrators/registry.h"
#include "scene/effect_analysis.h"
#include "film/error_estimate.h"

namespace spbpm {
namespace {

/// A phase (iterations between two synchronizations of every thread) lasts about
/// this long: long enough that what each synchronization costs (waiting for the
/// slowest group, and every group starting with backward paths while no maps
/// are open) stays small, short enough for the progress line, the stopping test
/// and the history.
constexpr double kPhaseSeconds = 1.0;
constexpr double kProgressInterval = 0.5;  // seconds
constexpr double kHistoryInterval = 1.0;   // seconds

HistoryPoint historyPoint(const RenderStats& s, double estimatedError, const FilmAccumulator& film,
                          const FloatImage* reference) {
    HistoryPoint h{s.seconds, s.iterations, s.counts.forwardRays, s.counts.backwardPaths, estimatedError};
    if (reference) h.referenceError = relativeRmsError(film.image(), *reference);
    return h;
}

/// How many iterations the next phase renders: whole rounds of about
/// kPhaseSeconds, no more than the iteration limit leaves, and none that would
/// end past the time limit (0: stop). secondsPerIteration is 0 before the first
/// phase, which renders a round, unless a resumed render has no time left.
int64_t phaseLength(const RenderSettings& settings, const RenderStats& stats, int64_t perRound,
                    double secondsPerIteration) {
    int64_t n = perRound;
    if (stats.iterations > 0 && stats.seconds >= settings.timeLimit) return 0;  // resumed with its time spent
    if (secondsPerIteration > 0) {
        auto rounds = [&](double seconds) { return int64_t(seconds / (secondsPerIteration * double(perRound))); };
        n = std::max<int64_t>(1, rounds(kPhaseSeconds)) * perRound;
        n = std::min(n, rounds(settings.timeLimit - stats.seconds) * perRound);
    }
    if (settings.iterations) n = std::min(n, *settings.iterations - stats.iterations);
    return n;
}

}  // namespace

RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const RenderHooks& hooks, RenderStats resumed) {
    const int threads = settings.resolvedThreads();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    // Only the effects asked for that the scene can produce are computed.
    const EffectAnalysis analysis = analyzeEffects(scene);
    RenderSettings effective = settings;
    effective.effects = analysis.active(settings.effects);
    // Making the integrator runs its pilots: their time is the render's.
    Timer setup;
    auto integrator = makeIntegrator(scene, effective, threads);
    const double setupSeconds = setup.seconds();
    const ProgressCallback& progress = hooks.progress;
    const FloatImage* reference = hooks.reference;

    RenderStats stats = std::move(resumed);
    stats.integrator = std::string(kIntegratorNames.name(settings.integrator));
    stats.method = std::string(kParallelMethodNames.name(settings.spbpm.method));
    stats.threads = threads;
    stats.layout = integrator->layout();
    stats.effects = {settings.effects, effective.effects, analysis.reason};
    stats.stopReason.clear();
    stats.iterations = film.iterations();
    const double secondsBefore = stats.seconds + setupSeconds;
    Timer clock;
    double secondsPerIteration = 0, lastReport = secondsBefore, lastErrorCheck = secondsBefore,
           lastHistory = secondsBefore;
    // The error estimate reads the whole film: compute it at most once a phase,
    // for whichever of the stopping test, the history and the progress line asks.
    int64_t errorIteration = -1;
    auto currentError = [&] {
        if (errorIteration != stats.iterations) {
            stats.estimatedError = estimatedError(film);
            errorIteration = stats.iterations;
        }
        return stats.estimatedError;
    };
    const int64_t perRound = integrator->iterationsPerRound();
    while (true) {
        const int64_t count = phaseLength(settings, stats, perRound, secondsPerIteration);
        if (count > 0) {
            Timer phaseClock;
            integrator->render(film.iterations(), count, film, stats.counts, stats.time);
            secondsPerIteration = phaseClock.seconds() / double(count);
            stats.iterations = film.iterations();
            stats.seconds = secondsBefore + clock.seconds();
            if (hooks.phaseDone) hooks.phaseDone(stats, film);
        }

        bool checkError = settings.accuracy && stats.iterations >= kMinIterationsForError &&
                          stats.seconds - lastErrorCheck >= kProgressInterval;
        if (checkError) {
            currentError();
            lastErrorCheck = stats.seconds;
        }
        if (hooks.interrupted && hooks.interrupted()) {
            stats.stopReason = "interrupted";
        } else if (hooks.targetMetTogether && hooks.targetMetTogether()) {
            stats.stopReason = "accuracy";
        } else if (settings.iterations && stats.iterations >= *settings.iterations) {
            stats.stopReason = "iterations";
        } else if (checkError && stats.estimatedError <= *settings.accuracy) {
            stats.stopReason = "accuracy";
        } else if (count <= 0 || stats.seconds + secondsPerIteration * double(perRound) > settings.timeLimit) {
            stats.stopReason = "time_limit";  // another round would pass the limit
        }
        if (stats.seconds - lastHistory >= kHistoryInterval && stats.stopReason.empty()) {
            stats.history.push_back(historyPoint(stats, currentError(), film, reference));
            lastHistory = stats.seconds;
        }
        if (progress && (!stats.stopReason.empty() || stats.seconds - lastReport >= kProgressInterval)) {
            currentError();
            progress(stats);
            lastReport = stats.seconds;
        }
        if (!stats.stopReason.empty()) break;
    }
    stats.history.push_back(historyPoint(stats, currentError(), film, reference));
    stats.budget.clear();
    if (film.iterations() > 0)
        for (int64_t i : {int64_t(0), film.iterations() - 1})
            if (auto mix = integrator->techniqueMix(film.slice().global(i))) stats.budget.push_back(*mix);
    return stats;
}

}  // namespace spbpm
