// The plain path tracer: one camera path per pixel and iteration, walked by
// pathRadiance (next-event estimation and BSDF sampling under MIS, Russian
// roulette after a few bounces). It shares the scene code with SPBPM and
// is the independent check of every SPBPM estimator, and the baseline in reports.
// It classifies each path by its vertices as SPBPM does (light_component.h), so
// that each component of one can be checked against the other's.
#pragma once
#include "integrators/common/integrator.h"
#include "integrators/common/trace_settings.h"

namespace spbpm {

class PathTracer final : public Integrator {
public:
    PathTracer(const Scene& scene, const TraceSettings& trace, int threads) : scene_(scene), trace_(trace), threads_(threads) {}
    /// One sample per pixel and iteration, every thread on the pixels of one iteration.
    void render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) override;
    ParallelLayout layout() const override { return {1, threads_, 0, std::nullopt}; }
    /// The radiance arriving along one camera sample's ray, times its filter
    /// weight, split by light component (only those in trace.effects).
    ComponentRgb radiance(const CameraSample& camera, Rng& rng, RayCounts& counts) const;

private:
    void iterate(int64_t index, FilmAccumulator& film, RayCounts& counts) const;

    const Scene& scene_;
    const TraceSettings& trace_;
    const int threads_;
};

}  // namespace spbpm
