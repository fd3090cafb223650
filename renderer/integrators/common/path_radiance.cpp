#include "integrators/common/path_radiance.h"
#include "integrators/common/direct_light.h"
#include "integrators/common/media_tracing.h"
#include "integrators/common/path_mis.h"

namespace spbpm {

namespace {

/// What a camera path has met so far, which decides the component of the light
/// it gathers next (light_component.h). As for SPBPM's photons, surfaces that
/// keep photons count as non-specular, those that pass the path on
/// (Material::keepsPhoton) as specular.
struct PathVertices {
    int nonSpecular = 0;             // non-specular surface vertices
    bool specularAfterFirst = false; // a specular vertex after the first non-specular one
    bool medium = false;             // a real collision in a medium

    /// Light reaching the current vertex's next one by an emitter hit.
    LightComponent ofEmission() const {
        if (medium) return LightComponent::Volume;
        if (nonSpecular == 0) return LightComponent::Direct;
        if (nonSpecular == 1) return specularAfterFirst ? LightComponent::Caustics : LightComponent::Direct;
        return LightComponent::Indirect;
    }
    /// Light sampled from a light at a vertex (in a medium, or on a surface without
    /// delta lobes: passing marks a near-specular one) about to be counted.
    LightComponent ofDirectLight(bool inMedium, bool passing) const {
        if (medium || inMedium) return LightComponent::Volume;
        if (nonSpecular == 0) return LightComponent::Direct;
        return nonSpecular == 1 && passing ? LightComponent::Caustics : LightComponent::Indirect;
    }
    /// Counts a surface vertex: non-specular if it scattered the path by a lobe of
    /// a surface that keeps photons.
    void countSurface(bool nonSpecularScattering) {
        if (nonSpecularScattering) ++nonSpecular;
        else if (nonSpecular > 0) specularAfterFirst = true;
    }
    /// Whether any light the path can still gather is wanted.
    bool canStillGive(Effects e) const {
        using C = LightComponent;
        if (medium) return e.has(C::Volume);
        if (nonSpecular >= 2) return e.has(C::Indirect) || e.has(C::Volume);
        if (nonSpecular == 1 && specularAfterFirst) return e.needsForwardRays();
        return e.bits != 0;
    }
};

}  // namespace

ComponentRgb pathRadiance(const Scene& scene, const TraceSettings& trace, const PathStart& start, Rng& rng,
                          RayCounts& counts, PhotonAtFirstVertex* photon) {
    const Effects effects = trace.effects;
    ComponentRgb L;
    Ray ray = start.ray;
    Rgb beta = start.beta;
    PathVertices path;
    path.medium = start.afterCollision;
    Rgb pastPhoton;  // what the path gathers where merges could find it too
    auto add = [&](LightComponent c, Rgb light, bool merges) {
        if (!effects.has(c)) return;
        L[c] += beta * light;
        if (merges) pastPhoton += beta * light;
    };
    bool specular = true;  // the camera counts as specular: emission seen directly takes full weight
    float bsdfPdf = 0;
    Vec3 from = ray.o;
    const Medium* medium = start.medium;
    BackwardPathMis mis;     // active beyond a photon that merges
    double pathLength = 0;   // from the start, for the photon's footprint
    float continuation = 1;  // past the vertex after the photon, the path goes on with this probability
    // max_depth counts path segments, as Mitsuba's does: 1 shows only emitters.
    for (int segments = start.segments; segments <= trace.maxDepth; ++segments) {
        // Delta tracking: reaching a surface (or escaping) through a medium happens
        // with the probability of the transmittance, so no T factor appears here.
        // The emission of media on the way (what the ray's start counted itself aside).
        const bool gathers = segments > start.segments || start.emissionAtFirstHit;
        const bool gathersMedia = gathers && effects.has(path.ofEmission());
        EmissionAlongRay emitted{from, bsdfPdf, specular, mis.active() ? &mis : nullptr, {}};
        Scattering event = nextScattering(scene, ray, medium, rng, beta, counts.backwardRays, gathersMedia ? &emitted : nullptr);
        if (!emitted.L.isBlack()) {
            L[path.ofEmission()] += emitted.L;
            if (mis.lightSampleMerges()) pastPhoton += emitted.L;
        }
        pathLength += double(event.distance);
        ScatteringVertex vertex;
        if (event.kind == Scattering::Kind::Medium) {
            vertex = ScatteringVertex::inMedium(event.p, medium);
            mis.arrive(event.distance, 1, false);
        } else {
            const SurfaceHit* hit = event.surface();
            mis.arrive(event.distance, hit ? std::abs(dot(ray.d, hit->ng)) : 1.0f, !hit);
            if (gathers)
                add(path.ofEmission(), emissionSeen(scene, from, ray.d, hit, bsdfPdf, specular, &mis), mis.emissionMerges());
            if (!hit) break;
            vertex = ScatteringVertex::onSurface(*hit, medium);
        }
        if (segments == trace.maxDepth || beta.isBlack()) break;
        // Beyond the direct light of its photon the path goes on with probability
        // `continuation` (its weights count it: the photon's merge density is divided by it).
        if (continuation < 1) {
            if (!(rng.uniform() < continuation)) break;
            beta *= 1 / continuation;
            continuation = 1;
        }
        Vec3 wo = -ray.d;
        // Up to its first non-specular vertex the path scatters by one part of a
        // mixed material (mixed_material.h), as SPBPM's backward paths do.
        if (path.nonSpecular == 0 && !path.medium) vertex.choosePart(wo, rng, beta);
        const Material* material = vertex.hit ? vertex.material : nullptr;
        const bool nonSpecular = !material || material->keepsPhoton();
        const bool sampleLight = !material || !material->isSpecular();  // no delta lobe
        const bool firstNonSpecular = nonSpecular && path.nonSpecular == 0 && !path.medium;
        const PhotonAtFirstVertex::Left left =
            photon && firstNonSpecular ? photon->leave(vertex, wo, beta, segments, pathLength) : PhotonAtFirstVertex::Left{};
        const LightComponent sampled = path.ofDirectLight(!vertex.hit, !nonSpecular);
        if (sampleLight && effects.has(sampled))
            add(sampled, sampleDirectLight(scene, vertex, wo, rng, counts.backwardRays, &mis), mis.lightSampleMerges());
        auto s = vertex.sample(wo, rng, Transport::Radiance);
        if (!s) break;
        // A mixed material's vertex is what its drawn lobe makes it: its mirror
        // or hole a specular one (every other material draws lobes of its kind).
        if (!vertex.hit) path.medium = true;
        else path.countSurface(nonSpecular && !s->specular);
        if (!path.canStillGive(effects)) break;
        if (left.mergeDensity > 0) {
            mis.leavePhoton(left.mergeDensity, s->pdf, vertex.cosine(s->wi));
            continuation = left.continuation;
        } else if (mis.active()) {
            mis.scatter(s->pdf, s->specular ? s->pdf : vertex.importancePdf(s->wi, wo), vertex.cosine(s->wi));
        }
        beta *= s->weight;
        specular = s->specular;
        bsdfPdf = s->pdf;
        from = vertex.position();
        medium = vertex.mediumToward(scene, s->wi);
        ray = Ray{vertex.origin(s->wi), s->wi};
        if (segments >= 4) {  // Russian roulette on the throughput
            float survive = std::min(1.0f, beta.maxValue());
            if (rng.uniform() >= survive) break;
            beta *= 1 / survive;
        }
    }
    if (photon) photon->wentOn(pastPhoton);
    return L;
}

}  // namespace spbpm
