// A map set: one synchronous group's backward photon maps of one iteration, the
// surface map, the volume map (in scenes with media), and N, the count of forward rays processed
// against them, which normalizes both. Every forward ray processed against the
// maps counts in N whether or not it deposits, whichever group traced it, and
// N and the flux sums grow by atomic adds only, so the estimate stays unbiased
// while other groups share the maps. A group has one map set, or two with
// overlapped sharing (one open to the other groups while it fills the other).
#pragma once
#include <atomic>
#include <memory>
#include <span>
#include "integrators/spbpm/backward_pass.h"
#include "integrators/spbpm/surface_photon_map.h"
#include "integrators/spbpm/volume_photon_map.h"

namespace spbpm {

/// What a block of forward rays left to deposit: its surface hits and beams.
struct ForwardBatch {
    std::vector<ForwardHit> hits;
    std::vector<ForwardBeam> beams;
    uint64_t rays = 0;  // forward rays traced, with or without hits

    void clear() {
        hits.clear();
        beams.clear();
        rays = 0;
    }
};

/// Thread seconds spent adding batches to maps, surface and volume apart.
struct DepositTime {
    double surface = 0, volume = 0;
};

class MapSet {
public:
    explicit MapSet(const Scene& scene);

    /// Takes one iteration's backward photons and builds both maps; N := 0.
    void build(BackwardPass::Result& backward);

    /// Processes a batch against both maps: deposits, and N += batch.rays.
    /// Thread-safe.
    void process(const ForwardBatch& batch, int maxDepth, RayCounts& counts, DepositTime& time);

    uint64_t forwardRays() const { return forwardRays_.load(std::memory_order_relaxed); }
    /// Step 4's merges, once the maps are closed: adds to L[slot] each photon's
    ///   surface: beta f / (N A) * sum Phi  (A the kernel's area, pi r^2 away from edges),
    ///   volume:  beta / (N pi r^2) * sum Phi f_p,
    /// to the component of the light it holds; returns the luminance added (its
    /// finite part: RayCounts::mergedLight).
    double addMergedLight(std::span<ComponentRgb> L) const;
    const SurfacePhotonMap& surface() const { return surface_; }
    const VolumePhotonMap* volume() const { return volume_.get(); }

private:
    SurfacePhotonMap surface_;
    std::unique_ptr<VolumePhotonMap> volume_;  // only in scenes with media
    std::atomic<uint64_t> forwardRays_{0};
};

}  // namespace spbpm
