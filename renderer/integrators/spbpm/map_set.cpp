#include "integrators/spbpm/map_set.h"
#include "geometry/geometry.h"
#include "core/timer.h"

namespace spbpm {

MapSet::MapSet(const Scene& scene) {
    if (scene.hasMedia()) volume_ = std::make_unique<VolumePhotonMap>(scene.geometry->device());
}

void MapSet::build(BackwardPass::Result& backward) {
    surface_.build(std::move(backward.photons));
    if (volume_) volume_->build(std::move(backward.volumePhotons));
    forwardRays_.store(0, std::memory_order_relaxed);
}

void MapSet::process(const ForwardBatch& batch, int maxDepth, RayCounts& counts, DepositTime& time) {
    Timer timer;
    surface_.deposit(batch.hits, maxDepth, counts);
    time.surface += timer.seconds();
    if (volume_) {
        timer.reset();
        volume_->deposit(batch.beams, maxDepth, counts);
        time.volume += timer.seconds();
    }
    forwardRays_.fetch_add(batch.rays, std::memory_order_relaxed);
}

}  // namespace spbpm
