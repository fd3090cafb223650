#include "integrators/common/media_tracing.h"

namespace spbpm {

std::optional<SurfaceHit> traceTransmittance(const Scene& scene, Ray ray, const Medium* medium, Rng& rng, Rgb& T,
                                             uint64_t& rays) {
    if (!scene.hasMedia()) return scene.geometry->intersectSurface(ray, rays);
    float scale = length(ray.d);  // world distance per unit of t
    Vec3 d = ray.d / scale;
    float travelled = 0;
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        auto hit = scene.geometry->intersect(ray);
        ++rays;
        float tEnd = hit ? hit->t : ray.tMax;
        if (medium) T *= medium->transmittance(ray.o, d, tEnd * scale, rng);
        if (!hit) return std::nullopt;
        travelled += hit->t;
        if (!hit->shape->material->isNull()) {
            hit->t = travelled;
            return hit;
        }
        if (T.isBlack()) return std::nullopt;
        medium = scene.mediumAcross(*hit, ray.d, medium);
        ray.o = offsetOrigin(*hit, ray.d);
        ray.tMax -= hit->t;
    }
    return std::nullopt;
}

Rgb shadowTransmittance(const Scene& scene, Ray ray, const Medium* medium, Rng& rng, uint64_t& rays) {
    if (!scene.hasMedia()) {
        ++rays;
        return scene.geometry->occluded(ray) ? Rgb(0) : Rgb(1);
    }
    Rgb T(1);
    return traceTransmittance(scene, ray, medium, rng, T, rays) ? Rgb(0) : T;
}

}  // namespace spbpm
