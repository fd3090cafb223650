#include "integrators/render_loop.h"
#include <tbb/global_control.h>
#include <tbb/info.h>
#include "integrators/common/timer.h"
#include "integrators/integrator.h"

namespace spbpm {
namespace {

/// The error estimate needs a few iterations in every bucket before it means much.
constexpr int64_t kMinIterationsForAccuracy = 4 * FilmAccumulator::kBuckets;
constexpr double kProgressInterval = 0.5;  // seconds
constexpr double kHistoryInterval = 1.0;   // seconds

HistoryPoint historyPoint(const RenderStats& s, double estimatedError) {
    return {s.seconds, s.iterations, s.counts.forwardRays, s.counts.backwardPaths, estimatedError};
}

}  // namespace

RenderStats renderProgressively(const Scene& scene, const RenderSettings& settings, FilmAccumulator& film,
                                const ProgressCallback& progress) {
    int threads = settings.threads > 0 ? settings.threads : tbb::info::default_concurrency();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    auto integrator = makeIntegrator(scene, settings);

    RenderStats stats;
    stats.integrator = settings.integrator;
    stats.method = settings.method;
    stats.threads = threads;
    Timer clock;
    double lastIteration = 0, lastReport = 0, lastErrorCheck = 0, lastHistory = 0;
    // The error estimate reads the whole film: compute it at most once an iteration,
    // for whichever of the stopping test, the history and the progress line asks.
    int64_t errorIteration = -1;
    auto currentError = [&] {
        if (errorIteration != stats.iterations) {
            stats.estimatedError = film.estimatedError();
            errorIteration = stats.iterations;
        }
        return stats.estimatedError;
    };
    while (true) {
        Timer iterationClock;
        integrator->iterate(film.iterations(), film, stats.counts, stats.time);
        lastIteration = iterationClock.seconds();
        stats.iterations = film.iterations();
        stats.seconds = clock.seconds();

        bool checkError = settings.accuracy && stats.iterations >= kMinIterationsForAccuracy &&
                          stats.seconds - lastErrorCheck >= kProgressInterval;
        if (checkError) {
            currentError();
            lastErrorCheck = stats.seconds;
        }
        if (settings.iterations && stats.iterations >= *settings.iterations) {
            stats.stopReason = "iterations";
        } else if (checkError && stats.estimatedError <= *settings.accuracy) {
            stats.stopReason = "accuracy";
        } else if (stats.seconds + lastIteration > settings.timeLimit) {
            stats.stopReason = "time_limit";  // another iteration would pass the limit
        }
        if (stats.seconds - lastHistory >= kHistoryInterval && stats.stopReason.empty()) {
            stats.history.push_back(historyPoint(stats, currentError()));
            lastHistory = stats.seconds;
        }
        if (progress && (!stats.stopReason.empty() || stats.seconds - lastReport >= kProgressInterval)) {
            currentError();
            progress(stats);
            lastReport = stats.seconds;
        }
        if (!stats.stopReason.empty()) break;
    }
    stats.history.push_back(historyPoint(stats, currentError()));
    return stats;
}

}  // namespace spbpm
