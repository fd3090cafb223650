#include "integrators/render_loop.h"
#include <tbb/global_control.h>
#include <algorithm>
#include <cmath>
#include <utility>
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
int64_t phaseLength(const StoppingRule& stop, const RenderStats& stats, int64_t perRound, double secondsPerIteration) {
    int64_t n = perRound;
    if (stats.iterations > 0 && stats.seconds >= stop.timeLimit) return 0;  // resumed with its time spent
    if (secondsPerIteration > 0) {
        auto rounds = [&](double seconds) {
            return int64_t(std::min(seconds / (secondsPerIteration * double(perRound)), 1e15));
        };
        n = std::max<int64_t>(1, rounds(kPhaseSeconds)) * perRound;
        n = std::min(n, rounds(stop.timeLimit - stats.seconds) * perRound);
    }
    if (stop.iterations) n = std::min(n, *stop.iterations - stats.iterations);
    return n;
}

}  // namespace

ProgressiveRender::ProgressiveRender(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                     RenderStats resumed)
    : film_(film), threads_(settings.resolvedThreads()), stats_(std::move(resumed)) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads_));
    // Only the effects asked for that the scene can produce are computed.
    const EffectAnalysis analysis = analyzeEffects(scene);
    effective_ = settings;
    effective_.effects = analysis.active(settings.effects);
    Timer setup;
    integrator_ = makeIntegrator(scene, effective_, threads_);
    pilotSeconds_ = setup.seconds();
    stats_.integrator = std::string(kIntegratorNames.name(settings.integrator));
    stats_.method = std::string(kParallelMethodNames.name(settings.spbpm.method));
    stats_.threads = threads_;
    stats_.layout = integrator_->layout();
    stats_.effects = {settings.effects, effective_.effects, analysis.reason};
    stats_.iterations = film.iterations();
    if (film.iterations() == 0) stats_.estimatedError = INFINITY;  // none yet
}

ProgressiveRender::~ProgressiveRender() = default;

const RenderStats& ProgressiveRender::run(const StoppingRule& stop, const RenderHooks& hooks) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads_));
    RenderStats& stats = stats_;
    FilmAccumulator& film = film_;
    stats.stopReason.clear();
    // The pilots' time is the render's, counted from its first phase on.
    const double secondsBefore = stats.seconds + std::exchange(pilotSeconds_, 0.0);
    Timer clock;
    double lastReport = secondsBefore, lastErrorCheck = secondsBefore, lastHistory = secondsBefore;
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
    const int64_t perRound = integrator_->iterationsPerRound();
    while (true) {
        // Polled before each phase, so that a stop asked for at the last one
        // (by the progress callback) costs no other.
        const bool interrupted = hooks.interrupted && hooks.interrupted();
        const int64_t count = interrupted ? 0 : phaseLength(stop, stats, perRound, secondsPerIteration_);
        if (count > 0) {
            Timer phaseClock;
            integrator_->render(film.iterations(), count, film, stats.counts, stats.time);
            secondsPerIteration_ = phaseClock.seconds() / double(count);
            stats.iterations = film.iterations();
            stats.seconds = secondsBefore + clock.seconds();
            if (hooks.phaseDone) hooks.phaseDone(stats, film);
        }

        bool checkError = stop.accuracy && stats.iterations >= kMinIterationsForError &&
                          stats.seconds - lastErrorCheck >= kProgressInterval;
        if (checkError) {
            currentError();
            lastErrorCheck = stats.seconds;
        }
        if (interrupted) {
            stats.stopReason = "interrupted";
        } else if (hooks.targetMetTogether && hooks.targetMetTogether()) {
            stats.stopReason = "accuracy";
        } else if (stop.iterations && stats.iterations >= *stop.iterations) {
            stats.stopReason = "iterations";
        } else if (checkError && stats.estimatedError <= *stop.accuracy) {
            stats.stopReason = "accuracy";
        } else if (count <= 0 || stats.seconds + secondsPerIteration_ * double(perRound) > stop.timeLimit) {
            stats.stopReason = "time_limit";  // another round would pass the limit
        }
        if (stats.seconds - lastHistory >= kHistoryInterval && stats.stopReason.empty()) {
            stats.history.push_back(historyPoint(stats, currentError(), film, hooks.reference));
            lastHistory = stats.seconds;
        }
        if (hooks.progress && (!stats.stopReason.empty() || stats.seconds - lastReport >= kProgressInterval)) {
            currentError();
            hooks.progress(stats);
            lastReport = stats.seconds;
        }
        if (!stats.stopReason.empty()) break;
    }
    // The last point of the run, unless the history has it (a run stopped
    // before its first phase).
    if (stats.history.empty() || stats.history.back().iterations != stats.iterations)
        stats.history.push_back(historyPoint(stats, currentError(), film, hooks.reference));
    currentError();
    stats.budget.clear();
    if (film.iterations() > 0)
        for (int64_t i : {int64_t(0), film.iterations() - 1})
            if (auto mix = integrator_->techniqueMix(film.slice().global(i))) stats.budget.push_back(*mix);
    return stats;
}

RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const RenderHooks& hooks, RenderStats resumed) {
    ProgressiveRender render(scene, settings, film, std::move(resumed));
    return render.run(StoppingRule::of(settings), hooks);
}

}  // namespace spbpm
