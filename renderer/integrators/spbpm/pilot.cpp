#include "integrators/spbpm/pilot.h"
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <algorithm>

namespace spbpm {

constexpr uint64_t kPilotRayBlock = 1024;

std::vector<uint32_t> pilotPixels(const Film& film, size_t most) {
    const size_t count = size_t(film.pixelCount()), taken = std::min(count, most);
    std::vector<uint32_t> pixels(taken);
    for (size_t i = 0; i < taken; ++i) pixels[i] = uint32_t(i * count / taken);
    return pixels;
}

void traceForwardRays(const ForwardPass& forward, MapSet& maps, int64_t index, uint64_t rays, int maxDepth,
                      RayCounts& counts) {
    tbb::combinable<RayCounts> local;
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, rays, kPilotRayBlock), [&](const tbb::blocked_range<uint64_t>& r) {
        ForwardBatch batch;
        DepositTime time;
        RayCounts& c = local.local();
        forward.traceBatch(index, 0, r.begin(), r.end(), batch, c);
        maps.process(batch, maxDepth, c, time);
    });
    local.combine_each([&](const RayCounts& c) { counts += c; });
}

}  // namespace spbpm
