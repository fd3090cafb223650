// The backward photon map: one iteration's backward photons, a hashed uniform
// grid over them (the paper's "voxelization"), the flux that forward rays add to
// each, and the count of forward rays processed against the map, which
// normalizes its estimate:
//   Lphot(v) = beta_v / (N pi r_v^2) * sum_j Phi_j f(x_v, w_o, w_j),  |x_v - y_j| < r_v.
#pragma once
#include <atomic>
#include <memory>
#include <vector>
#include "core/rgb.h"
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
};

class BackwardPhotonMap {
public:
    /// Takes this iteration's photons and builds the grid over them in parallel.
    void build(std::vector<BackwardPhoton> photons);
    void clear();

    const std::vector<BackwardPhoton>& photons() const { return photons_; }
    bool empty() const { return photons_.empty(); }

    /// Adds Phi f to every backward photon within its radius of the hit whose path
    /// joined to this one stays within maxDepth segments; counts the deposits (and any
    /// non-finite contribution, which is dropped). Thread-safe: the flux sums are atomic.
    void deposit(const ForwardHit& hit, int maxDepth, RayCounts& counts);
    /// Counts forward rays processed against the map, whether they deposited or not.
    void countForwardRays(uint64_t n) { forwardRays_.fetch_add(n, std::memory_order_relaxed); }
    uint64_t forwardRays() const { return forwardRays_.load(std::memory_order_relaxed); }

    /// sum_j Phi_j f for photon i (not yet divided by N pi r^2, nor times beta).
    Rgb flux(size_t i) const;

private:
    struct AtomicRgb {
        std::atomic<double> r{0}, g{0}, b{0};
    };
    size_t cellHash(int x, int y, int z) const;
    int cellCoordinate(float x, int axis) const;

    std::vector<BackwardPhoton> photons_;
    std::unique_ptr<AtomicRgb[]> flux_;
    std::atomic<uint64_t> forwardRays_{0};

    // The grid: cells of side cellSize_, hashed into cellStart_.size() - 1 slots;
    // slot h holds entries [cellStart_[h], cellStart_[h + 1]), the photons whose
    // radius overlaps a cell hashed to h. Each entry repeats the photon's position
    // and radius, so the distance test reads one contiguous run of memory.
    struct Entry {
        Vec3 p;
        float radius2;
    };
    Vec3 origin_;
    float invCellSize_ = 1;
    size_t hashMask_ = 0;
    std::vector<uint32_t> cellStart_;
    std::vector<Entry> entries_;
    std::vector<uint32_t> entryPhoton_;  // the photon of each entry
};

}  // namespace spbpm
