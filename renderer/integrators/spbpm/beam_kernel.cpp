#include "integrators/spbpm/beam_kernel.h"
#include <algorithm>
#include "core/frame.h"
#include "geometry/geometry.h"
#include "scene/scene.h"

namespace spbpm {

KernelBoundary kernelBoundary(const Scene& scene, Vec3 p, const Medium* medium, float r, uint64_t& rays) {
    KernelBoundary nearest;
    // A frame off the scene's axes, so that the probes of a photon in an
    // axis-aligned room do not all run along its walls.
    const Frame frame(kOffAxisDirection);
    for (Vec3 axis : {frame.s, frame.t, frame.n})
        for (Vec3 d : {axis, -axis}) {
            ++rays;
            auto hit = scene.geometry->intersect(Ray{p, d, r});
            if (!hit) continue;
            // Beams go on through a null surface into another medium (they
            // deposit into any volume photon), and end at every other surface.
            if (hit->shape->isNullSurface && scene.mediumAcross(*hit, d, medium) != nullptr) continue;
            const Vec3 away = dot(hit->ng, d) > 0 ? hit->ng : -hit->ng;
            const float distance = std::max(0.0f, dot(hit->p - p, away));
            if (distance < nearest.distance) nearest = {away, distance};
        }
    return nearest;
}

float kernelInsideFraction(const KernelBoundary& boundary, float radius2, Vec3 w) {
    if (!(boundary.distance * boundary.distance < radius2)) return 1;
    const float r = std::sqrt(radius2);
    const float cosine = dot(boundary.n, w), sine2 = 1 - cosine * cosine;
    // The chord's distance from the centre, over r: at least 1 (no cut) when
    // the disk lies nearly parallel to the plane.
    if (!(boundary.distance * boundary.distance < r * r * sine2)) return 1;
    const float c = boundary.distance / (r * std::sqrt(sine2));
    const float segment = std::acos(c) - c * std::sqrt(std::max(0.0f, 1 - c * c));  // over r^2
    return 1 - segment / float(M_PI);  // at least 1/2: the photon is on its side
}

}  // namespace spbpm
