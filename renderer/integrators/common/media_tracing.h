// Rays through the scene's media. Every integrator walks its paths with these two
// functions, so the surface renderer and the volumetric one are the same code: in
// a scene without media both reduce to a plain surface query.
//
// nextScattering: where a path scatters next. Null surfaces are crossed (medium
// boundaries switch the medium), free flights are sampled by delta tracking in
// each medium crossed, and the result is the first real collision in a medium or
// the first surface that scatters.
//
// traceTransmittance: the first scattering surface along a ray and the
// transmittance of the media up to it (exact in homogeneous media, ratio tracking
// in grids), for shadow rays and the emission found by BSDF or phase sampling.
#pragma once
#include <optional>
#include <type_traits>
#include "media/tracking.h"
#include "scene/scene.h"

namespace spbpm {

struct Scattering {
    enum class Kind { Escaped, Surface, Medium } kind = Kind::Escaped;
    // Kind::Surface: the hit, t the distance from the ray's origin. Left
    // unconstructed otherwise: zeroing it on every bounce cost the surface loop
    // 5 % (SurfaceHit is trivially copyable, so assigning it is all it needs).
    union {
        SurfaceHit hit;
    };
    Vec3 p;                         // Kind::Medium: the collision
    const Medium* medium = nullptr; // Kind::Medium: the medium it happened in
    float distance = 0;             // from the ray's origin to the event (Surface, Medium)

    Scattering() {}
    /// The surface hit, or nullptr when there is none (escaped, or in a medium).
    const SurfaceHit* surface() const { return kind == Kind::Surface ? &hit : nullptr; }
};
static_assert(std::is_trivially_copyable_v<SurfaceHit>);

/// A stretch of a path inside a medium over which its weight is constant.
struct MediumPiece {
    Vec3 a, w;     // start and (unit) direction
    float length;  // ends at the next real collision, surface or null collision
    Rgb beta;
};

/// The walk through media of nextScattering, kept out of line so that scenes
/// without media run a tight surface loop.
template <typename OnPiece>
[[gnu::noinline]] Scattering walkMedia(const Scene& scene, Ray ray, const Medium*& medium, Rng& rng, Rgb& beta,
                                       uint64_t& rays, OnPiece& onPiece) {
    Scattering s;
    float travelled = 0;
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        auto closest = scene.geometry->closestHit(ray);
        ++rays;
        float tHit = closest ? closest->t : INFINITY;
        if (medium) {
            FreeFlight flight = sampleFreeFlight(*medium, ray.o, ray.d, tHit, rng, beta, [&](float t0, float t1, Rgb b) {
                onPiece(MediumPiece{ray.o + ray.d * t0, ray.d, t1 - t0, b});
            });
            if (flight.collided) {
                beta *= albedo(flight.at);
                s.kind = Scattering::Kind::Medium;
                s.p = ray.o + ray.d * flight.t;
                s.medium = medium;
                s.distance = travelled + flight.t;
                return s;
            }
        }
        if (!closest) return s;
        travelled += closest->t;
        // The hit's geometry only now that the ray has reached it.
        if (!closest->shape->isNullSurface) {
            s.kind = Scattering::Kind::Surface;
            scene.geometry->surfaceHit(ray, *closest, s.hit);
            s.hit.t = s.distance = travelled;
            return s;
        }
        SurfaceHit hit;
        scene.geometry->surfaceHit(ray, *closest, hit);
        medium = scene.mediumAcross(hit, ray.d, medium);
        ray.o = offsetOrigin(hit, ray.d);
    }
    return s;
}

/// Walks ray (unit direction) from medium `medium`, which is updated at every
/// boundary crossed. beta takes the tracking weights and, at a medium collision,
/// the albedo there. onPiece(MediumPiece) sees each stretch travelled in a medium.
template <typename OnPiece>
Scattering nextScattering(const Scene& scene, const Ray& ray, const Medium*& medium, Rng& rng, Rgb& beta,
                          uint64_t& rays, OnPiece&& onPiece) {
    if (scene.hasMedia()) {
        // Copies go to the out-of-line walk: were the caller's own variables to
        // escape into it, the compiler would keep them in memory on every path.
        const Medium* m = medium;
        Rng r = rng;
        Rgb b = beta;
        Scattering s = walkMedia(scene, ray, m, r, b, rays, onPiece);
        medium = m;
        rng = r;
        beta = b;
        return s;
    }
    Scattering s;
    if (scene.geometry->intersectSurface(ray, rays, s.hit)) {
        s.kind = Scattering::Kind::Surface;
        s.distance = s.hit.t;
    }
    return s;
}

inline Scattering nextScattering(const Scene& scene, const Ray& ray, const Medium*& medium, Rng& rng, Rgb& beta,
                                 uint64_t& rays) {
    return nextScattering(scene, ray, medium, rng, beta, rays, [](const MediumPiece&) {});
}

/// The first non-null surface on ray (any direction length; t in its units) before
/// ray.tMax, multiplying T by the transmittance of the media crossed up to it.
std::optional<SurfaceHit> traceTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, Rgb& T,
                                             uint64_t& rays);

/// The transmittance between a point and a light sample: 0 when a surface blocks it.
Rgb shadowTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, uint64_t& rays);

}  // namespace spbpm
