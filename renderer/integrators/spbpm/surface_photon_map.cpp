#include "integrators/spbpm/surface_photon_map.h"
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_scan.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include "core/warp.h"
#include "integrators/common/path_mis.h"
#include "materials/material.h"

namespace spbpm {
namespace {

constexpr double kCellRadii = 3;
constexpr float kMaxCellsAcross = 16;
/// The kernel's support (integrators/spbpm/surface_kernel.h) lies in the slab
/// +-0.1 r about the photon's tangent plane: planar surfaces keep the whole disk,
/// and a surface of curvature radius R keeps it while r < 0.2 R.
constexpr float kSlabThickness2 = kSlabHalfThickness * kSlabHalfThickness;

}  // namespace

size_t SurfacePhotonMap::cellHash(int x, int y, int z) const {
    return ((uint32_t(x) * 73856093u) ^ (uint32_t(y) * 19349663u) ^ (uint32_t(z) * 83492791u)) & hashMask_;
}

/// The grid coordinate along one axis, clamped so that a far-away point cannot
/// overflow the integer (it then hashes to some cell and fails the distance test).
int SurfacePhotonMap::cellCoordinate(float x, int axis) const {
    return int(std::clamp(std::floor((x - origin_[axis]) * invCellSize_), -1e9f, 1e9f));
}

void SurfacePhotonMap::build(std::vector<BackwardPhoton> photons) {
    photons_ = std::move(photons);
    const size_t n = photons_.size();
    targets_.reset(new Target[n]);
    edges_.clear();
    for (size_t i = 0; i < n; ++i) {
        const BackwardPhoton& ph = photons_[i];
        Target& t = targets_[i];
        t.ng = ph.ng;
        t.ns = ph.ns;
        t.segments = ph.segments;
        t.mergeDensity = ph.mergeDensity;
        t.edgeCount = uint8_t(ph.kernel.edgeCount);
        t.glossy = ph.glossy.material != nullptr;
        t.firstEdge = uint32_t(edges_.size());
        edges_.insert(edges_.end(), ph.kernel.edges.begin(), ph.kernel.edges.begin() + ph.kernel.edgeCount);
    }
    if (n == 0) return;

    // Cells kCellRadii mean radii wide: a photon overlaps (1 + 2 / kCellRadii)^3
    // cells on average, and a query scans the photons of one cell.
    struct Extent {
        Bounds3 bounds;
        double radiusSum = 0;
        float maxRadius = 0;
    };
    Extent e = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, n), Extent{},
        [&](const tbb::blocked_range<size_t>& r, Extent acc) {
            for (size_t i = r.begin(); i != r.end(); ++i) {
                float r = std::sqrt(photons_[i].radius2);
                acc.bounds.extend(photons_[i].p);
                acc.radiusSum += r;
                acc.maxRadius = std::max(acc.maxRadius, r);
            }
            return acc;
        },
        [](Extent a, const Extent& b) {
            a.bounds.extend(b.bounds);
            a.radiusSum += b.radiusSum;
            a.maxRadius = std::max(a.maxRadius, b.maxRadius);
            return a;
        });
    // ... but never so small that the largest photon spans more than kMaxCellsAcross
    // cells per axis, so a few huge radii (a floor to the horizon) stay cheap.
    float cellSize = std::max(float(kCellRadii * e.radiusSum / double(n)), 2 * e.maxRadius / kMaxCellsAcross);
    origin_ = e.bounds.lower;
    invCellSize_ = 1 / cellSize;

    size_t slots = 1;
    while (slots < 2 * n) slots <<= 1;
    hashMask_ = slots - 1;

    // The slots of the cells a photon's radius overlaps, each once: two of its
    // cells may hash to the same slot, and the photon must not sit there twice.
    auto slotsOf = [&](const BackwardPhoton& ph, std::vector<size_t>& out) {
        float r = std::sqrt(ph.radius2);
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            lo[a] = cellCoordinate(ph.p[a] - r, a);
            hi[a] = cellCoordinate(ph.p[a] + r, a);
        }
        out.clear();
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) out.push_back(cellHash(x, y, z));
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
    };

    // Pass 1: count the entries of each slot.
    std::vector<std::atomic<uint32_t>> count(slots);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<size_t> cells;
        for (size_t i = r.begin(); i != r.end(); ++i) {
            slotsOf(photons_[i], cells);
            for (size_t h : cells) count[h].fetch_add(1, std::memory_order_relaxed);
        }
    });
    // Exclusive prefix sum into cellStart_.
    cellStart_.assign(slots + 1, 0);
    uint64_t total = 0;
    for (size_t h = 0; h < slots; ++h) {
        total += count[h].load(std::memory_order_relaxed);
        if (total > UINT32_MAX) throw std::runtime_error("the backward photon map has more than 2^32 grid entries");
        cellStart_[h + 1] = uint32_t(total);
    }
    // Pass 2: fill, each slot from its end downwards.
    entries_.resize(cellStart_[slots]);
    for (size_t h = 0; h < slots; ++h) count[h].store(cellStart_[h + 1], std::memory_order_relaxed);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<size_t> cells;
        for (size_t i = r.begin(); i != r.end(); ++i) {
            slotsOf(photons_[i], cells);
            for (size_t h : cells)
                entries_[count[h].fetch_sub(1, std::memory_order_relaxed) - 1] = {photons_[i].p, photons_[i].radius2,
                                                                                  uint32_t(i)};
        }
    });
}

size_t SurfacePhotonMap::slotOf(Vec3 p) const {
    return cellHash(cellCoordinate(p.x, 0), cellCoordinate(p.y, 1), cellCoordinate(p.z, 2));
}

void SurfacePhotonMap::deposit(std::span<const ForwardHit> batch, int maxDepth, RayCounts& counts) {
    if (photons_.empty()) return;
    // A non-finite hit is counted and dropped before anything hashes its position.
    std::span<const ForwardHit> hits = batch;
    std::vector<ForwardHit> finite;
    auto isFinite = [](const ForwardHit& h) { return h.flux.isFinite() && spbpm::isFinite(h.p); };
    if (!std::all_of(batch.begin(), batch.end(), isFinite)) {
        for (const ForwardHit& h : batch) {
            if (isFinite(h)) finite.push_back(h);
            else ++counts.rejectedSamples;
        }
        hits = finite;
    }
    constexpr size_t kAhead = 8;  // hits between prefetching a slot and using it
    const size_t n = hits.size();
    size_t slots[2 * kAhead];     // ring of the slots of hits k .. k + 2 kAhead - 1
    for (size_t k = 0; k < std::min(n, 2 * kAhead); ++k) {
        slots[k] = slotOf(hits[k].p);
        __builtin_prefetch(&cellStart_[slots[k]]);
    }
    for (size_t k = 0; k < n; ++k) {
        if (k + kAhead < n) {  // its slot's start is in cache by now: fetch its entries
            const Entry* first = entries_.data() + cellStart_[slots[(k + kAhead) % (2 * kAhead)]];
            __builtin_prefetch(first);
            __builtin_prefetch(first + 3);
        }
        size_t slot = slots[k % (2 * kAhead)];
        if (k + 2 * kAhead < n) {
            size_t next = slotOf(hits[k + 2 * kAhead].p);
            slots[k % (2 * kAhead)] = next;
            __builtin_prefetch(&cellStart_[next]);
        }
        depositOne(hits[k], slot, maxDepth, counts);
    }
}

void SurfacePhotonMap::depositOne(const ForwardHit& hit, size_t slot, int maxDepth, RayCounts& counts) {
    for (uint32_t k = cellStart_[slot]; k < cellStart_[slot + 1]; ++k) {
        const Entry& e = entries_[k];
        if (lengthSquared(e.p - hit.p) >= e.radius2) continue;
        Target& t = targets_[e.photon];
        // The kernel's support: the same side of the same surface (normals less
        // than 30 degrees apart, the forward ray arriving in the photon's
        // hemisphere, geometric and shading), within a thin slab around the
        // photon's tangent plane, so that a parallel surface just behind or in
        // front (a light under a ceiling) does not leak in, and on the photon's
        // side of its walls. A glossy photon takes light from both sides, its
        // BSDF deciding what crosses. (Written as !(x > 0) so that a NaN fails too.)
        float cosGeometric = dot(t.ng, hit.wi), cosShading = dot(t.ns, hit.wi);
        if (t.glossy) {
            if (!(std::abs(dot(t.ng, hit.n)) > kSameSurfaceCos) || !(cosGeometric * cosShading > 0)) continue;
        } else if (!(dot(t.ng, hit.n) > kSameSurfaceCos) || !(cosGeometric > 0) || !(cosShading > 0)) {
            continue;
        }
        const Vec3 offset = hit.p - e.p;
        float height = dot(offset, t.ng);
        if (!(height * height < kSlabThickness2 * e.radius2)) continue;
        const KernelEdge* edge = edges_.data() + t.firstEdge;
        if (!std::all_of(edge, edge + t.edgeCount, [&](const KernelEdge& w) { return dot(offset, w.m) < w.h; })) continue;
        if (int(t.segments) + hit.segments > maxDepth) continue;
        // The flux arrived through the geometric surface; the BSDF integrates
        // against the shading cosine: L = f Phi |w . ns| / |w . ng| / (N pi r^2).
        Rgb flux = hit.flux * (cosShading / cosGeometric);
        // The backward path would have sampled the direction with density cos / pi
        // (Lambertian) or its BSDF's.
        float pdfCamera = cosShading * kInvPi;
        if (t.glossy) {  // its BSDF sits in the photon itself: a third cache line, for glossy photons only
            const GlossyPhoton& g = photons_[e.photon].glossy;
            const SurfaceHit at = g.hit(e.p, t.ng, t.ns);
            flux *= g.material->eval(at, g.wo, hit.wi);
            pdfCamera = g.material->pdf(at, g.wo, hit.wi);
        }
        // spbpm-mis: the merge's share of the path.
        if (t.mergeDensity > 0) flux *= mergeWeight(pdfCamera, hit.misLight, t.mergeDensity);
        std::atomic<double>* sum = t.flux[fluxIndex(hit.component)];
        sum[0].fetch_add(flux.r, std::memory_order_relaxed);
        sum[1].fetch_add(flux.g, std::memory_order_relaxed);
        sum[2].fetch_add(flux.b, std::memory_order_relaxed);
        ++counts.deposits;
        counts.causticDeposits += hit.component == LightComponent::Caustics;
    }
}

Rgb SurfacePhotonMap::flux(size_t i, LightComponent component) const {
    const std::atomic<double>* sum = targets_[i].flux[fluxIndex(component)];
    return {float(sum[0].load(std::memory_order_relaxed)), float(sum[1].load(std::memory_order_relaxed)),
            float(sum[2].load(std::memory_order_relaxed))};
}

}  // namespace spbpm
