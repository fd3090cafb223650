#include "integrators/common/media_tracing.h"
#include <cmath>

namespace spbpm {

std::optional<SurfaceHit> traceTransmittance(const Scene& scene, const Ray& start, const Medium* medium, Rng& rng, Rgb& T,
                                             uint64_t& rays) {
    if (!scene.hasMedia()) return scene.geometry->intersectSurface(start, rays);
    Ray ray = start;
    // A finite ray keeps its end point: after each crossing it is re-aimed at it,
    // since stepping off a null surface moves the origin off the line, by as much
    // as a light sample's end point is stepped off the light.
    const bool finite = std::isfinite(ray.tMax);
    const Vec3 end = finite ? ray.o + ray.d * ray.tMax : Vec3();
    float travelled = 0;  // in units of the original direction's length
    const float scale0 = length(ray.d);
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        auto hit = scene.geometry->intersect(ray);
        ++rays;
        float scale = length(ray.d);  // world distance per unit of t
        if (medium) T *= medium->transmittance(ray.o, ray.d / scale, (hit ? hit->t : ray.tMax) * scale, rng);
        if (!hit) return std::nullopt;
        travelled += hit->t * scale / scale0;
        if (!hit->shape->isNullSurface) {
            hit->t = travelled;
            return hit;
        }
        if (T.isBlack()) return std::nullopt;
        medium = scene.mediumAcross(*hit, ray.d, medium);
        ray.o = offsetOrigin(*hit, ray.d);
        if (finite) ray = Ray{ray.o, end - ray.o, 1.0f};
    }
    return std::nullopt;
}

Rgb shadowTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, uint64_t& rays) {
    if (!scene.hasMedia()) {
        ++rays;
        return scene.geometry->occluded(ray) ? Rgb(0) : Rgb(1);
    }
    Rgb T(1);
    return traceTransmittance(scene, ray, medium, rng, T, rays) ? Rgb(0) : T;
}

}  // namespace spbpm
