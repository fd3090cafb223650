// The plain path tracer: next-event estimation and BSDF sampling under MIS,
// Russian roulette after a few bounces. It shares the scene code with SPBPM and
// is the independent check of every SPBPM estimator, and the baseline in reports.
#pragma once
#include "integrators/integrator.h"

namespace spbpm {

class PathTracer final : public Integrator {
public:
    PathTracer(const Scene& scene, const RenderSettings& settings) : scene_(scene), settings_(settings) {}
    /// One sample per pixel.
    void iterate(int64_t index, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) override;
    /// The radiance arriving along one camera ray.
    Rgb radiance(Ray ray, Rng& rng, RayCounts& counts) const;

private:
    const Scene& scene_;
    const RenderSettings& settings_;
};

}  // namespace spbpm
