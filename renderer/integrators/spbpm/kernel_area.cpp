#include "integrators/spbpm/kernel_area.h"
#include <algorithm>
#include <cmath>
#include "core/frame.h"

namespace spbpm {
namespace {

constexpr float kCos30 = 0.8660254f;

}  // namespace

float kernelArea(const Geometry& geometry, const BackwardPhoton& photon, int directions, Rng& rng, uint64_t& rays) {
    const float r2 = photon.radius2, r = std::sqrt(r2);
    if (directions == 0 || !(r > 0)) return float(M_PI) * r2;
    // Two probes per direction, in the middle of the deposit slab: 0.05 r above the
    // surface a wall ends the disk (a concave edge); 0.05 r below it, inside a
    // solid, the solid's side ends it (a convex edge). What a probe finds counts
    // only if it is turned more than 30 degrees from the photon's surface: a
    // curved surface meeting its own tangent plane (a probe inside a sphere) does
    // not end the disk.
    Frame frame(photon.ng);
    const Vec3 lift = photon.ng * (0.05f * r);
    float phase = rng.uniform();
    double sum = 0;
    for (int k = 0; k < directions; ++k) {
        float phi = 2 * float(M_PI) * (float(k) + phase) / float(directions);
        Vec3 d = frame.toWorld({std::cos(phi), std::sin(phi), 0});
        float reach = r;
        for (Vec3 origin : {photon.p + lift, photon.p - lift})
            if (auto hit = geometry.intersectSurface(Ray{origin, d, reach}, rays))
                if (std::abs(dot(hit->ng, photon.ng)) < kCos30) reach = hit->t;
        sum += double(reach) * reach;
    }
    // 2 pi / directions per direction, times 1/2; never below a tenth of the disk,
    // so that a photon deep in a corner cannot divide by (almost) nothing.
    double area = M_PI * sum / directions;
    return float(std::max(area, 0.1 * M_PI * r2));
}

}  // namespace spbpm
