#include "integrators/spbpm/kernel_area.h"
#include <algorithm>
#include <cmath>
#include "core/frame.h"

namespace spbpm {
namespace {

constexpr float kCos30 = 0.8660254f;
constexpr int kBisections = 2;

/// Whether the photon's surface is there at distance t along the tangent d: a
/// short ray down through the deposit slab (+-0.1 r) finds a surface turned less
/// than 30 degrees from the photon's.
bool surfaceAt(const Geometry& geometry, const BackwardPhoton& photon, Vec3 d, float t, float r, uint64_t& rays) {
    Vec3 top = photon.p + d * t + photon.ng * (0.1f * r);
    auto hit = geometry.intersectSurface(Ray{top, -photon.ng, 0.2f * r}, rays);
    return hit && std::abs(dot(hit->ng, photon.ng)) > kCos30;
}

}  // namespace

float kernelArea(const Geometry& geometry, const BackwardPhoton& photon, int directions, Rng& rng, uint64_t& rays) {
    const float r2 = photon.radius2, r = std::sqrt(r2);
    if (directions == 0 || !(r > 0)) return float(M_PI) * r2;
    Frame frame(photon.ng);
    const Vec3 lift = photon.ng * (0.05f * r);
    float phase = rng.uniform();
    double sum = 0;
    for (int k = 0; k < directions; ++k) {
        float phi = 2 * float(M_PI) * (float(k) + phase) / float(directions);
        Vec3 d = frame.toWorld({std::cos(phi), std::sin(phi), 0});
        // Two probes along the tangent, in the middle of the deposit slab: 0.05 r
        // above the surface a wall ends the disk (a concave edge); 0.05 r below it,
        // inside a solid, the solid's side ends it (a convex edge). What they find
        // counts only if it is turned more than 30 degrees from the photon's surface,
        // so that a curved surface does not cut its own disk.
        float reach = r;
        for (Vec3 origin : {photon.p + lift, photon.p - lift})
            if (auto hit = geometry.intersectSurface(Ray{origin, d, reach}, rays))
                if (std::abs(dot(hit->ng, photon.ng)) < kCos30) reach = hit->t;
        // Then whether the surface reaches that far: an open sheet just ends (a free
        // edge). If not, bisection places the end to an eighth of the reach.
        if (!surfaceAt(geometry, photon, d, 0.99f * reach, r, rays)) {
            float there = 0, gone = reach;
            for (int step = 0; step < kBisections; ++step) {
                float mid = 0.5f * (there + gone);
                (surfaceAt(geometry, photon, d, mid, r, rays) ? there : gone) = mid;
            }
            reach = 0.5f * (there + gone);
        }
        sum += double(reach) * reach;
    }
    // 2 pi / directions per direction, times 1/2; never below a tenth of the disk,
    // so that a photon deep in a corner cannot divide by (almost) nothing.
    double area = M_PI * sum / directions;
    return float(std::max(area, 0.1 * M_PI * r2));
}

}  // namespace spbpm
