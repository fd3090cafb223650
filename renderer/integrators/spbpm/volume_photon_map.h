// The volume backward photon map: one iteration's volume photons in an Embree
// BVH of user primitives (each photon the sphere of its radius), queried with
// forward-ray pieces inside media. A piece from a with unit direction w and
// length l adds to photon v when its closest approach lies on the piece and within
// the radius (a beam-against-point estimate with a 2D kernel):
//   t = w . (x_v - a) in [0, l],   d^2 = |x_v - a|^2 - t^2 < r_v^2,
//   Lphot(v) = beta_v / (N pi r_v^2) * sum_s Phi_s f_p(w_o, -w_s).
// The piece ends at the forward ray's next real collision, so 1[t < l] estimates
// the transmittance and no T factor appears (docs/method.md).
#pragma once
#include <embree3/rtcore.h>
#include <atomic>
#include <memory>
#include <span>
#include <vector>
#include "integrators/common/render_stats.h"
#include "integrators/spbpm/volume_photon.h"

namespace spbpm {

/// A forward-ray piece in a medium that may deposit: after at least one
/// scattering event, with constant flux along it.
struct ForwardBeam {
    Vec3 a, w;
    float length;
    Rgb flux;
    int segments;  // path segments from the light to the end of this piece
    float misLight = 0;  // spbpm-mis: the forward ray's ForwardRayMis::alongSegment() (path_mis.h)
};

class VolumePhotonMap {
public:
    explicit VolumePhotonMap(RTCDevice device) : device_(device) {}
    ~VolumePhotonMap();
    VolumePhotonMap(const VolumePhotonMap&) = delete;
    VolumePhotonMap& operator=(const VolumePhotonMap&) = delete;

    /// Takes this iteration's photons and builds the BVH over them.
    void build(std::vector<VolumePhoton> photons);

    const std::vector<VolumePhoton>& photons() const { return photons_; }

    /// Adds each beam's flux, weighted by the phase function, to every photon it
    /// passes within the radius of and whose path joined to it stays within
    /// maxDepth segments. Thread-safe: the sums are atomic.
    void deposit(std::span<const ForwardBeam> beams, int maxDepth, RayCounts& counts) const;

    /// sum_s Phi_s f_p(w_o, -w_s) for photon i.
    Rgb flux(size_t i) const;

private:
    struct Query;
    static void bounds(const RTCBoundsFunctionArguments* args);
    static void intersect(const RTCIntersectFunctionNArguments* args);
    static void occluded(const RTCOccludedFunctionNArguments* args);

    RTCDevice device_;
    RTCScene bvh_ = nullptr;
    std::vector<VolumePhoton> photons_;
    std::unique_ptr<std::atomic<double>[]> flux_;  // three per photon
};

}  // namespace spbpm
