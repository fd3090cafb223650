#include "integrators/spbpm/volume_photon_map.h"
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>
#include <cmath>
#include <stdexcept>
#include "geometry/geometry.h"
#include "media/phase_function.h"
#include "integrators/common/path_mis.h"

namespace spbpm {
namespace {

/// 10 bits of x spread to every third bit.
uint32_t spreadBits(uint32_t x) {
    x = (x | (x << 16)) & 0x030000FF;
    x = (x | (x << 8)) & 0x0300F00F;
    x = (x | (x << 4)) & 0x030C30C3;
    x = (x | (x << 2)) & 0x09249249;
    return x;
}

/// Orders the photons along a Morton curve, so that the photons of one BVH leaf,
/// which a beam tests one after another, lie close together in memory.
void sortSpatially(std::vector<VolumePhoton>& photons) {
    Bounds3 b = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, photons.size()), Bounds3{},
        [&](const tbb::blocked_range<size_t>& r, Bounds3 acc) {
            for (size_t i = r.begin(); i != r.end(); ++i) acc.extend(photons[i].p);
            return acc;
        },
        [](Bounds3 a, const Bounds3& c) {
            a.extend(c);
            return a;
        });
    Vec3 extent = max(b.diagonal(), Vec3(1e-30f));
    std::vector<std::pair<uint32_t, uint32_t>> keys(photons.size());
    tbb::parallel_for(size_t(0), photons.size(), [&](size_t i) {
        Vec3 q = (photons[i].p - b.lower);
        auto cell = [&](int a) { return uint32_t(std::clamp(q[a] / extent[a] * 1023.0f, 0.0f, 1023.0f)); };
        keys[i] = {spreadBits(cell(0)) | (spreadBits(cell(1)) << 1) | (spreadBits(cell(2)) << 2), uint32_t(i)};
    });
    tbb::parallel_sort(keys.begin(), keys.end());
    std::vector<VolumePhoton> sorted(photons.size());
    tbb::parallel_for(size_t(0), photons.size(), [&](size_t i) { sorted[i] = photons[keys[i].second]; });
    photons = std::move(sorted);
}

}  // namespace

/// The context of one beam query: Embree hands it to the occlusion callback.
struct VolumePhotonMap::Query {
    RTCIntersectContext context;  // first, so that Embree's pointer is also ours
    const VolumePhotonMap* map;
    const ForwardBeam* beam;
    int maxDepth;
    uint64_t deposits;
    uint64_t rejected;
};

VolumePhotonMap::~VolumePhotonMap() {
    if (bvh_) rtcReleaseScene(bvh_);
}

void VolumePhotonMap::bounds(const RTCBoundsFunctionArguments* args) {
    const auto* map = static_cast<const VolumePhotonMap*>(args->geometryUserPtr);
    const VolumePhoton& ph = map->photons_[args->primID];
    float r = std::sqrt(ph.radius2);
    *args->bounds_o = {ph.p.x - r, ph.p.y - r, ph.p.z - r, 0, ph.p.x + r, ph.p.y + r, ph.p.z + r, 0};
}

/// Never called: the map is only queried with rtcOccluded1.
void VolumePhotonMap::intersect(const RTCIntersectFunctionNArguments*) {}

/// The deposit itself, for every photon whose box the beam's ray crosses. It never
/// reports a hit, so Embree goes on to every other candidate.
void VolumePhotonMap::occluded(const RTCOccludedFunctionNArguments* args) {
    auto* query = reinterpret_cast<Query*>(args->context);
    const VolumePhotonMap& map = *query->map;
    const ForwardBeam& beam = *query->beam;
    const VolumePhoton& ph = map.photons_[args->primID];
    if (beam.segments + ph.segments > query->maxDepth) return;
    Vec3 v = ph.p - beam.a;
    float t = dot(v, beam.w);
    if (t < 0 || t > beam.length) return;
    if (lengthSquared(v) - t * t >= ph.radius2) return;
    // Only within the kernel's support, divided by its part of the beam's disk (beam_kernel.h).
    if (!inKernelSupport(ph.boundary, ph.radius2, beam.w * t - v)) return;
    const PhaseFunction phase(ph.g);
    float merged = ph.merged.of(phase.eval(ph.wo, -beam.w));
    // spbpm-mis: the merge's share of the path.
    if (ph.mergeDensity > 0) merged *= mergeWeight(phase.pdf(ph.wo, -beam.w), beam.misLight, ph.mergeDensity);
    Rgb add = beam.flux * (merged / kernelInsideFraction(ph.boundary, ph.radius2, beam.w));
    if (!add.isFinite()) {
        ++query->rejected;
        return;
    }
    std::atomic<double>* sum = &map.flux_[3 * size_t(args->primID)];
    for (int c = 0; c < 3; ++c) sum[c].fetch_add(double(add[c]), std::memory_order_relaxed);
    ++query->deposits;
}

void VolumePhotonMap::build(std::vector<VolumePhoton> photons) {
    photons_ = std::move(photons);
    sortSpatially(photons_);
    flux_.reset(new std::atomic<double>[3 * photons_.size()]);
    for (size_t i = 0; i < 3 * photons_.size(); ++i) flux_[i].store(0, std::memory_order_relaxed);
    if (bvh_) rtcReleaseScene(bvh_);
    bvh_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(bvh_, RTC_BUILD_QUALITY_MEDIUM);  // rebuilt every iteration; a better tree pays back in queries
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, unsigned(photons_.size()));
    rtcSetGeometryUserData(g, this);
    rtcSetGeometryBoundsFunction(g, &bounds, this);
    rtcSetGeometryIntersectFunction(g, &intersect);
    rtcSetGeometryOccludedFunction(g, &occluded);
    rtcCommitGeometry(g);
    rtcAttachGeometry(bvh_, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(bvh_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw std::runtime_error("Embree: building the volume photon map failed");
}

void VolumePhotonMap::deposit(std::span<const ForwardBeam> beams, int maxDepth, RayCounts& counts) const {
    if (photons_.empty()) return;
    Query query;
    rtcInitIntersectContext(&query.context);
    query.map = this;
    query.maxDepth = maxDepth;
    query.deposits = query.rejected = 0;
    for (const ForwardBeam& beam : beams) {
        query.beam = &beam;
        RTCRay ray;
        setEmbreeRay(ray, Ray{beam.a, beam.w, beam.length});
        rtcOccluded1(bvh_, &query.context, &ray);
    }
    counts.beamQueries += beams.size();
    counts.volumeDeposits += query.deposits;
    counts.rejectedSamples += query.rejected;
}

Rgb VolumePhotonMap::flux(size_t i) const {
    const std::atomic<double>* s = &flux_[3 * i];
    return {float(s[0].load(std::memory_order_relaxed)), float(s[1].load(std::memory_order_relaxed)),
            float(s[2].load(std::memory_order_relaxed))};
}

}  // namespace spbpm
