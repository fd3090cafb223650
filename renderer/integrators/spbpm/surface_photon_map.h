// The backward photon map: one iteration's backward photons, a hashed uniform
// grid over them (the paper's "voxelization"), and the flux that forward rays add
// to each. With N the forward rays processed against it (MapSet counts them):
//   Lphot(v) = beta_v f_v / (N pi r_v^2) * sum_j Phi_j,  |x_v - y_j| < r_v,
// where f_v is a Lambertian photon's BSDF value, the same for every arriving
// direction in its hemisphere, so only the flux needs summing; a glossy photon
// sums f_v(wo, wi_j) Phi_j instead (its f_v is 1).
#pragma once
#include <atomic>
#include <memory>
#include <span>
#include <vector>
#include "core/rgb.h"
#include "scene/light_component.h"
#include "integrators/common/render_stats.h"
#include "integrators/spbpm/backward_photon.h"

namespace spbpm {

/// A forward-ray hit that may deposit: after at least one scattering event, on a
/// non-specular surface.
struct ForwardHit {
    Vec3 p;
    Vec3 n;          // geometric normal on the side the forward ray arrived from
    Vec3 wi;         // towards where the forward ray came from
    Rgb flux;        // Phi_j
    int segments;    // path segments from the light to here
    LightComponent component = LightComponent::Indirect;  // or caustics, or volume (after a medium)
    float misLight = 0;  // spbpm-mis: the forward ray's ForwardRayMis::atVertex() (path_mis.h)
};

class SurfacePhotonMap {
public:
    /// Takes this iteration's photons and builds the grid over them in parallel.
    void build(std::vector<BackwardPhoton> photons);

    const std::vector<BackwardPhoton>& photons() const { return photons_; }

    /// Adds Phi to every backward photon within its radius of the hit, on the same
    /// side of the same surface, whose path joined to this one stays within maxDepth
    /// segments; counts the deposits (and drops and counts a non-finite flux).
    /// Thread-safe: the flux sums are atomic. A batch of hits is processed as a
    /// pipeline that prefetches each hit's grid cell a few hits ahead, since the
    /// grid lookups, not the arithmetic, are what a deposit waits for.
    void deposit(std::span<const ForwardHit> hits, int maxDepth, RayCounts& counts);
    /// sum_j Phi_j for photon i, over the hits of one component.
    Rgb flux(size_t i, LightComponent component) const;

private:
    /// What a deposit reads and writes of one photon: the flux of every
    /// component forward rays carry (direct light has none), two cache lines.
    static constexpr int kFluxComponents = 3;  // indirect, caustics, volume
    struct alignas(64) Target {
        Vec3 ng, ns;
        uint16_t segments = 0;
        uint8_t edgeCount = 0;    // its kernel's walls: edges_[firstEdge ..)
        bool glossy = false;      // its BSDF is evaluated by each deposit: the photon's GlossyPhoton
        uint32_t firstEdge = 0;
        float mergeDensity = 0;   // the photon's
        std::atomic<double> flux[kFluxComponents][3] = {};
    };
    static_assert(sizeof(Target) == 128, "a deposit reads two cache lines of its photon");
    static_assert(SurfaceKernel::kMaxEdges <= UINT8_MAX);
    /// A grid entry repeats the photon's position and radius, so the distance test
    /// reads one contiguous run of memory.
    struct Entry {
        Vec3 p;
        float radius2;
        uint32_t photon;
    };
    /// Where a component's flux sits in Target::flux: direct light is never deposited.
    static size_t fluxIndex(LightComponent c) { return size_t(c) - 1; }
    size_t cellHash(int x, int y, int z) const;
    int cellCoordinate(float x, int axis) const;
    size_t slotOf(Vec3 p) const;
    void depositOne(const ForwardHit& hit, size_t slot, int maxDepth, RayCounts& counts);

    std::vector<BackwardPhoton> photons_;
    std::unique_ptr<Target[]> targets_;
    std::vector<KernelEdge> edges_;  // the kernels' walls, apart: most photons have none

    // The grid: cells of side 1 / invCellSize_, hashed into cellStart_.size() - 1
    // slots; slot h holds entries_[cellStart_[h] .. cellStart_[h + 1]), the photons
    // whose radius overlaps a cell hashed to h.
    Vec3 origin_;
    float invCellSize_ = 1;
    size_t hashMask_ = 0;
    std::vector<uint32_t> cellStart_;
    std::vector<Entry> entries_;
};

}  // namespace spbpm
