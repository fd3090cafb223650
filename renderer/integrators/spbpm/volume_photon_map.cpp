#include "integrators/spbpm/volume_photon_map.h"
#include <cmath>
#include <stdexcept>
#include "media/phase_function.h"

namespace spbpm {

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
    Rgb add = beam.flux * PhaseFunction(ph.g).eval(ph.wo, -beam.w);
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
    flux_.reset(new std::atomic<double>[3 * photons_.size()]);
    for (size_t i = 0; i < 3 * photons_.size(); ++i) flux_[i].store(0, std::memory_order_relaxed);
    if (bvh_) rtcReleaseScene(bvh_);
    bvh_ = rtcNewScene(device_);
    rtcSetSceneBuildQuality(bvh_, RTC_BUILD_QUALITY_LOW);  // rebuilt every iteration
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
        RTCRay ray{};
        ray.org_x = beam.a.x; ray.org_y = beam.a.y; ray.org_z = beam.a.z;
        ray.dir_x = beam.w.x; ray.dir_y = beam.w.y; ray.dir_z = beam.w.z;
        ray.tnear = 0;
        ray.tfar = beam.length;
        ray.mask = ~0u;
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
