// A vertex where a path scatters: on a surface, by its BSDF (with the cosine at
// the shading normal), or at a collision in a medium, by its phase function. Direct
// light and path continuation treat the two alike through this one interface.
#pragma once
#include <optional>
#include "materials/material.h"
#include "media/medium.h"
#include "scene/scene.h"

namespace spbpm {

struct ScatteringVertex {
    const SurfaceHit* hit = nullptr;      // a surface vertex, or nullptr for a medium vertex
    Vec3 p;                               // a medium vertex's position
    const Medium* medium = nullptr;       // the medium the path arrived in
    const Material* material = nullptr;   // what a surface vertex scatters by: its shape's, or a part of it

    static ScatteringVertex onSurface(const SurfaceHit& h, const Medium* arrivedIn) {
        return {&h, h.p, arrivedIn, h.shape->material};
    }
    static ScatteringVertex inMedium(Vec3 p, const Medium* m) { return {nullptr, p, m, nullptr}; }

    Vec3 position() const { return p; }
    /// f(wo, wi) |cos(wi, ns)| on a surface, the phase function in a medium.
    Rgb f(Vec3 wo, Vec3 wi) const {
        if (!hit) return Rgb(medium->phase().eval(wo, wi));
        return material->eval(*hit, wo, wi) * std::abs(dot(wi, hit->ns));
    }
    /// |cos| of w at the geometric normal, for densities per unit area; 1 in a medium.
    float cosine(Vec3 w) const { return hit ? std::abs(dot(w, hit->ng)) : 1.0f; }
    float pdf(Vec3 wo, Vec3 wi) const {
        return hit ? material->pdf(*hit, wo, wi) : medium->phase().pdf(wo, wi);
    }
    /// The density with which a forward ray arriving from wo leaves towards wi.
    float importancePdf(Vec3 wo, Vec3 wi) const {
        return hit ? material->importancePdf(*hit, wo, wi) : medium->phase().pdf(wo, wi);
    }
    /// Samples the BSDF or the phase function (weight f / pdf, exactly 1 for phases).
    std::optional<BsdfSample> sample(Vec3 wo, Rng& rng, Transport mode) const {
        // Which of the lobe's choice and the direction's pair is drawn first is
        // the compiler's (GCC: the pair); it is kept so that every build's
        // images stay as they were.
        if (hit) return material->sample(*hit, wo, rng.uniform(), rng.uniform2D(), mode);
        Vec3 wi = medium->phase().sample(wo, rng.uniform2D());
        return BsdfSample{wi, Rgb(1), medium->phase().pdf(wo, wi), false};
    }
    /// A mixed material's part for this vertex, drawn (the path's weight takes its factor).
    void choosePart(Vec3 wo, Rng& rng, Rgb& beta) {
        if (!hit || material->kind() != Material::Kind::Mixed) return;
        const Material::Part part = material->choosePart(*hit, wo, rng.uniform());
        material = part.material;
        beta *= part.weight;
    }
    /// Where a ray in direction wi leaves from, and the medium it travels in.
    Vec3 origin(Vec3 wi) const { return hit ? offsetOrigin(*hit, wi) : p; }
    const Medium* mediumToward(const Scene& scene, Vec3 wi) const {
        return hit ? scene.mediumAcross(*hit, wi, medium) : medium;
    }
};

}  // namespace spbpm
