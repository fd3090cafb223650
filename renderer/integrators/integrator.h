// What the render loop drives: an integrator adds one iteration (an independent
// estimate of every pixel) to the film at a time. The plain path tracer and SPBPM
// are the two kinds.
#pragma once
#include <memory>
#include "core/random.h"
#include "integrators/common/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "scene/scene.h"

namespace spbpm {

class Integrator {
public:
    virtual ~Integrator() = default;
    /// Renders iteration `index` (0, 1, 2, ...) into the film and calls its endIteration().
    virtual void iterate(int64_t index, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) = 0;
};

std::unique_ptr<Integrator> makeIntegrator(const Scene& scene, const RenderSettings& settings);

/// A seed per (render seed, iteration, stream): iterations and pixels draw from
/// decorrelated PCG streams, so an image does not depend on thread scheduling.
inline Rng rngFor(uint64_t seed, int64_t iteration, uint64_t stream) {
    return Rng(seed * 0x9E3779B97F4A7C15ULL + uint64_t(iteration), stream);
}

}  // namespace spbpm
