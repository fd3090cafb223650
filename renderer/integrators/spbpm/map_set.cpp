#include "integrators/spbpm/map_set.h"
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <functional>
#include "geometry/geometry.h"
#include "core/timer.h"
#include "core/warp.h"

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

double MapSet::addMergedLight(std::span<ComponentRgb> L) const {
    const double n = double(forwardRays());
    if (!(n > 0)) return 0;
    tbb::combinable<double> merged;
    auto add = [&](ComponentRgb& to, LightComponent c, Rgb light) {
        to[c] += light;
        if (light.isFinite()) merged.local() += double(luminance(light));
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, surface_.photons().size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t j = r.begin(); j != r.end(); ++j) {
            const BackwardPhoton& ph = surface_.photons()[j];
            const Rgb scale = ph.beta * ph.f * float(1.0 / (n * double(ph.kernel.area)));
            for (LightComponent c : {LightComponent::Indirect, LightComponent::Caustics, LightComponent::Volume})
                add(L[ph.slot], c, scale * surface_.flux(j, c));
        }
    });
    if (volume_)
        tbb::parallel_for(tbb::blocked_range<size_t>(0, volume_->photons().size()), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t j = r.begin(); j != r.end(); ++j) {
                const VolumePhoton& ph = volume_->photons()[j];
                add(L[ph.slot], LightComponent::Volume, ph.beta * volume_->flux(j) * float(1.0 / (n * double(kPi) * double(ph.radius2))));
            }
        });
    return merged.combine(std::plus<double>());
}

}  // namespace spbpm
