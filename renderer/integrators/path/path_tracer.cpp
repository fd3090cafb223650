#include "integrators/path/path_tracer.h"
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include "integrators/common/path_radiance.h"
#include "core/timer.h"

namespace spbpm {

ComponentRgb PathTracer::radiance(const CameraSample& camera, Rng& rng, RayCounts& counts) const {
    return pathRadiance(scene_, trace_, PathStart{camera.ray, scene_.cameraMedium, Rgb(camera.weight)}, rng, counts);
}

void PathTracer::render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) {
    Timer timer;
    for (int64_t i = first; i < first + count; ++i) iterate(film.slice().global(i), film, counts);
    film.completeIterations(count);
    time.backward += timer.seconds();
}

void PathTracer::iterate(int64_t index, FilmAccumulator& film, RayCounts& counts) const {
    tbb::combinable<RayCounts> local;
    tbb::parallel_for(tbb::blocked_range<int>(0, scene_.film.pixelCount(), 256), [&](const tbb::blocked_range<int>& r) {
        RayCounts& c = local.local();
        for (int p = r.begin(); p != r.end(); ++p) {
            Rng rng = cameraPathRng(trace_, index, uint32_t(p));
            ComponentRgb L = radiance(scene_.cameraSample(uint32_t(p), rng), rng, c);
            ++c.backwardPaths;
            if (!L.total().isFinite()) {
                ++c.rejectedSamples;
                L = {};
            }
            film.add(size_t(p), index, L);
        }
    });
    local.combine_each([&](const RayCounts& c) { counts += c; });
}

}  // namespace spbpm
