#include "integrators/spbpm/photon_map.h"
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_scan.h>
#include <cmath>
#include "materials/material.h"

namespace spbpm {
namespace {

struct CellRange {
    int lo[3], hi[3];
};

void atomicAdd(std::atomic<double>& a, double v) { a.fetch_add(v, std::memory_order_relaxed); }

}  // namespace

size_t BackwardPhotonMap::cellHash(int x, int y, int z) const {
    return ((uint32_t(x) * 73856093u) ^ (uint32_t(y) * 19349663u) ^ (uint32_t(z) * 83492791u)) & hashMask_;
}

/// The grid coordinate along one axis, clamped so that a far-away point cannot
/// overflow the integer (it then hashes to some cell and fails the distance test).
int BackwardPhotonMap::cellCoordinate(float x, int axis) const {
    return int(std::clamp(std::floor((x - origin_[axis]) * invCellSize_), -1e9f, 1e9f));
}

void BackwardPhotonMap::clear() {
    photons_.clear();
    entries_.clear();
    entryPhoton_.clear();
    cellStart_.clear();
    forwardRays_.store(0);
}

void BackwardPhotonMap::build(std::vector<BackwardPhoton> photons) {
    photons_ = std::move(photons);
    forwardRays_.store(0);
    const size_t n = photons_.size();
    flux_.reset(new AtomicRgb[n]);
    if (n == 0) return;

    // Cells twice the mean radius: a photon overlaps about 2^3 cells.
    struct Extent {
        Bounds3 bounds;
        double radiusSum = 0;
    };
    Extent e = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, n), Extent{},
        [&](const tbb::blocked_range<size_t>& r, Extent acc) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                acc.bounds.extend(photons_[i].p);
                acc.radiusSum += std::sqrt(photons_[i].radius2);
            }
            return acc;
        },
        [](Extent a, const Extent& b) {
            a.bounds.extend(b.bounds);
            a.radiusSum += b.radiusSum;
            return a;
        });
    float cellSize = float(2 * e.radiusSum / double(n));
    origin_ = e.bounds.lower;
    invCellSize_ = 1 / cellSize;

    auto cellsOf = [&](const BackwardPhoton& ph) {
        float r = std::sqrt(ph.radius2);
        CellRange c;
        for (int a = 0; a < 3; ++a) {
            c.lo[a] = cellCoordinate(ph.p[a] - r, a);
            c.hi[a] = cellCoordinate(ph.p[a] + r, a);
        }
        return c;
    };
    auto forEachCell = [&](const CellRange& c, auto&& f) {
        for (int z = c.lo[2]; z <= c.hi[2]; ++z)
            for (int y = c.lo[1]; y <= c.hi[1]; ++y)
                for (int x = c.lo[0]; x <= c.hi[0]; ++x) f(cellHash(x, y, z));
    };

    size_t slots = 1;
    while (slots < 4 * n) slots <<= 1;
    hashMask_ = slots - 1;

    // Pass 1: count the entries of each slot.
    std::vector<std::atomic<uint32_t>> count(slots);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i)
            forEachCell(cellsOf(photons_[i]), [&](size_t h) { count[h].fetch_add(1, std::memory_order_relaxed); });
    });
    // Exclusive prefix sum into cellStart_.
    cellStart_.assign(slots + 1, 0);
    for (size_t h = 0; h < slots; ++h) cellStart_[h + 1] = cellStart_[h] + count[h].load(std::memory_order_relaxed);
    // Pass 2: fill, each slot from its end downwards.
    entries_.resize(cellStart_[slots]);
    entryPhoton_.resize(cellStart_[slots]);
    for (size_t h = 0; h < slots; ++h) count[h].store(cellStart_[h + 1], std::memory_order_relaxed);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i)
            forEachCell(cellsOf(photons_[i]), [&](size_t h) {
                uint32_t k = count[h].fetch_sub(1, std::memory_order_relaxed) - 1;
                entries_[k] = {photons_[i].p, photons_[i].radius2};
                entryPhoton_[k] = uint32_t(i);
            });
    });
}

void BackwardPhotonMap::deposit(const ForwardHit& hit, int maxDepth, RayCounts& counts) {
    if (photons_.empty()) return;
    size_t h = cellHash(cellCoordinate(hit.p.x, 0), cellCoordinate(hit.p.y, 1), cellCoordinate(hit.p.z, 2));
    for (uint32_t k = cellStart_[h]; k < cellStart_[h + 1]; ++k) {
        if (lengthSquared(entries_[k].p - hit.p) >= entries_[k].radius2) continue;
        uint32_t i = entryPhoton_[k];
        const BackwardPhoton& ph = photons_[i];
        if (dot(ph.ng, hit.n) <= 0) continue;  // the far side of a surface
        if (ph.segments + hit.segments > maxDepth) continue;
        Rgb f = ph.material->eval(ph.surface(), ph.wo, hit.wi);
        Rgb contribution = hit.flux * f;
        if (contribution.isBlack()) continue;
        if (!contribution.isFinite()) {
            ++counts.rejectedSamples;
            continue;
        }
        atomicAdd(flux_[i].r, contribution.r);
        atomicAdd(flux_[i].g, contribution.g);
        atomicAdd(flux_[i].b, contribution.b);
        ++counts.deposits;
    }
}

Rgb BackwardPhotonMap::flux(size_t i) const {
    return {float(flux_[i].r.load(std::memory_order_relaxed)), float(flux_[i].g.load(std::memory_order_relaxed)),
            float(flux_[i].b.load(std::memory_order_relaxed))};
}

}  // namespace spbpm
