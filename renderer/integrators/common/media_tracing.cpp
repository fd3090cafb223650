#include "integrators/common/media_tracing.h"
#include <cmath>
#include "integrators/common/direct_light.h"

namespace spbpm {

namespace {

/// The transmittance of one medium over [0, tMax) of o + t d (d unit); where
/// emission is given and the medium emits, by ratio tracking that gathers it,
/// the weight at each tentative collision T0 (the transmittance so far) times
/// the running ratio.
Rgb transmittanceGathering(const Scene& scene, const Medium& medium, Vec3 o, Vec3 d, float tMax, Rng& rng, Rgb T0,
                           EmissionAlongRay* emission) {
    if (!emission || !medium.emits()) return medium.transmittance(o, d, tMax, rng);
    return ratioTrackingTransmittance(medium, o, d, tMax, rng, [&](float t, float mu, const MediumCoefficients& c, Rgb T) {
        if (!c.emission.isBlack()) emission->gather(scene, medium, o + d * t, c, T0 * T, mu);
    });
}

}  // namespace

void EmissionAlongRay::gather(const Scene& scene, const Medium& medium, Vec3 x, const MediumCoefficients& c, Rgb beta, float mu) {
    L += beta * c.emission * (mediumEmissionWeight(scene, medium, x, c, *this) / mu);
}

std::optional<SurfaceHit> traceTransmittance(const Scene& scene, const Ray& start, const Medium* medium, Rng& rng, Rgb& T,
                                             uint64_t& rays, EmissionAlongRay* emission, const Medium** endMedium) {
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
        if (medium) T *= transmittanceGathering(scene, *medium, ray.o, ray.d / scale, (hit ? hit->t : ray.tMax) * scale, rng, T, emission);
        if (!hit) {
            if (endMedium) *endMedium = medium;
            return std::nullopt;
        }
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

Rgb shadowTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, uint64_t& rays,
                        const Medium* emitting) {
    if (!scene.hasMedia()) {
        ++rays;
        return scene.geometry->occluded(ray) ? Rgb(0) : Rgb(1);
    }
    Rgb T(1);
    const Medium* end = nullptr;
    if (traceTransmittance(scene, ray, medium, rng, T, rays, nullptr, &end)) return Rgb(0);
    return emitting && end != emitting ? Rgb(0) : T;
}

}  // namespace spbpm
