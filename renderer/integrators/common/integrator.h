// What the render loop drives: an integrator renders iterations (independent
// estimates of every pixel) into the film, a phase of several at a time; its
// threads synchronize only at the end of a phase. The plain path tracer and
// SPBPM are the two kinds (integrators/registry.h makes them).
#pragma once
#include <memory>
#include <optional>
#include "core/random.h"
#include "film/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "integrators/common/trace_settings.h"
#include "scene/scene.h"

namespace spbpm {

class Integrator {
public:
    virtual ~Integrator() = default;
    /// Renders the film's iterations [first, first + count), local indices of
    /// its slice (global iteration film.slice().global(i)), and completes them.
    virtual void render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) = 0;
    /// The iterations that keep every thread busy: phases are made of whole rounds.
    virtual int iterationsPerRound() const { return 1; }
    virtual ParallelLayout layout() const = 0;
    /// spbpm-mis: the forward rays and the continuation of iteration `index`.
    virtual std::optional<TechniqueMix> techniqueMix(int64_t /*index*/) const { return std::nullopt; }
};

/// A seed per (render seed, iteration, stream): iterations and pixels draw from
/// decorrelated PCG streams, so an image does not depend on thread scheduling.
inline Rng rngFor(uint64_t seed, int64_t iteration, uint64_t stream) {
    return Rng(seed * 0x9E3779B97F4A7C15ULL + uint64_t(iteration), stream);
}

/// The numbers of `pixel`'s camera path at `iteration`: its stream, drawn from
/// the pixel's stratified pairs first unless the render asks for independent
/// numbers (render.sampler).
inline Rng cameraPathRng(const TraceSettings& trace, int64_t iteration, uint32_t pixel) {
    Rng rng = rngFor(trace.seed, iteration, pixel);
    if (trace.sampler == PathSampler::Stratified) rng.stratify(StratifiedSequence(trace.seed, iteration, pixel));
    return rng;
}

}  // namespace spbpm
