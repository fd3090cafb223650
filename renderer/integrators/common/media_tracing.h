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
//
// Both can gather the light that emitting media give along the ray
// (EmissionAlongRay), at the tentative collisions of their tracking.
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

class BackwardPathMis;

/// The light emitting media give along one ray of a path, gathered at the
/// tracking's tentative collisions (media/tracking.h), each weighted by MIS
/// against the light sampling of the same point at the ray's start
/// (lights/medium_light.h gives both densities).
struct EmissionAlongRay {
    Vec3 from;                 // the vertex the ray leaves
    float directionPdf = 0;    // the density of the ray's direction there
    bool unweighted = true;    // that vertex sampled no light (the camera, a delta lobe): full weight
    const BackwardPathMis* mis = nullptr;  // spbpm-mis beyond its photon: the weight counts merges
    Rgb L;                     // the light gathered, times the weight the walk carried

    /// At a tentative collision x at rate mu in `medium`, with the walk's weight
    /// beta before it: adds beta sigma_a Le(x) / mu, weighted.
    void gather(const Scene& scene, const Medium& medium, Vec3 x, const MediumCoefficients& c, Rgb beta, float mu);
};

/// The walk through media of nextScattering, kept out of line so that scenes
/// without media run a tight surface loop.
template <typename OnPiece>
[[gnu::noinline]] Scattering walkMedia(const Scene& scene, Ray ray, const Medium*& medium, Rng& rng, Rgb& beta,
                                       uint64_t& rays, OnPiece& onPiece, EmissionAlongRay* emission) {
    Scattering s;
    float travelled = 0;
    for (int crossing = 0; crossing <= kMaxNullCrossings; ++crossing) {
        auto closest = scene.geometry->closestHit(ray);
        ++rays;
        float tHit = closest ? closest->t : INFINITY;
        if (medium) {
            const Medium& m = *medium;
            const bool gather = emission && m.emits();
            FreeFlight flight = sampleFreeFlight(
                m, ray.o, ray.d, tHit, rng, beta,
                [&](float t0, float t1, Rgb b) { onPiece(MediumPiece{ray.o + ray.d * t0, ray.d, t1 - t0, b}); },
                [&](float t, float mu, const MediumCoefficients& c, Rgb b) {
                    if (gather && !c.emission.isBlack()) emission->gather(scene, m, ray.o + ray.d * t, c, b, mu);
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
/// the albedo there. onPiece(MediumPiece) sees each stretch travelled in a medium;
/// emission, where given, gathers the light of emitting media on the way.
template <typename OnPiece>
Scattering nextScattering(const Scene& scene, const Ray& ray, const Medium*& medium, Rng& rng, Rgb& beta,
                          uint64_t& rays, OnPiece&& onPiece, EmissionAlongRay* emission = nullptr) {
    if (scene.hasMedia()) {
        // Copies go to the out-of-line walk: were the caller's own variables to
        // escape into it, the compiler would keep them in memory on every path.
        const Medium* m = medium;
        Rng r = rng;
        Rgb b = beta;
        Scattering s = walkMedia(scene, ray, m, r, b, rays, onPiece, emission);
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
                                 uint64_t& rays, EmissionAlongRay* emission = nullptr) {
    return nextScattering(scene, ray, medium, rng, beta, rays, [](const MediumPiece&) {}, emission);
}

/// The first non-null surface on ray (any direction length; t in its units) before
/// ray.tMax, multiplying T by the transmittance of the media crossed up to it.
/// emission, where given, gathers the light of emitting media on the way (with
/// the running transmittance as its weight); endMedium, where given, is set to
/// the medium at the ray's end when no surface is hit.
std::optional<SurfaceHit> traceTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, Rgb& T,
                                             uint64_t& rays, EmissionAlongRay* emission = nullptr,
                                             const Medium** endMedium = nullptr);

/// The transmittance between a point and a light sample: 0 when a surface blocks
/// it, or when the sample is a point of an emitting medium (emitting) and the
/// ray ends outside that medium.
Rgb shadowTransmittance(const Scene& scene, const Ray& ray, const Medium* medium, Rng& rng, uint64_t& rays,
                        const Medium* emitting = nullptr);

}  // namespace spbpm
