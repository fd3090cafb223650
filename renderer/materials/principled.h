// Mitsuba 3's principled BSDF (Burley 2012, "Physically based shading at Disney",
// and 2015, "Extending the Disney BRDF to a BSDF with integrated subsurface
// scattering", as Mitsuba's principled.cpp builds it). With wo the view, wi the
// light, h = normalize(wo + wi), in the shading frame (x along u), on the front,
//   f cos_i = F_p(wo . h) D(h) G / (4 cos_o)                          main specular
//           + spec_trans (1 - metallic) sqrt(base) x a rough dielectric's transmission
//           + (clearcoat / 4) F_s(0.04, wo . h) D_cc(h) G_cc cos_i      clearcoat
//           + (1 - metallic) base / pi (lerp(f_diff + f_retro, f_ss, flatness)) cos_i
//           + sheen (1 - metallic) S(wi . h) c_sheen cos_i              sheen
// with D and G GGX of alpha = max(0.001, roughness^2) (divided and multiplied by
// sqrt(1 - 0.9 anisotropic) along u and v), F_p the blend of the dielectric
// Fresnel of eta, a Schlick Fresnel of base_color (metallic) and one tinted by
// it (spec_tint); D_cc GTR1 of alpha lerp(0.1, 0.001, clearcoat_gloss) and G_cc
// the separable Smith GGX of roughness 0.25 (Mitsuba's clearcoat has no
// 1 / (4 cos_o cos_i)); S(c) = (1 - c)^5 the Schlick weight; f_diff = (1 - S_o / 2)
// (1 - S_i / 2), f_retro = R (S_o + S_i + S_o S_i (R - 1)), R = 2 roughness (wi . h)^2;
// f_ss Hanrahan-Krueger's flat subsurface, 1.25 (F_ss (1 / (cos_o + cos_i) - 1/2) + 1/2).
// Sampling picks the diffuse, clearcoat or main specular lobe in proportion to
// (1 - metallic), clearcoat / 4 and 1 (each times its sampling rate), then a
// cosine, a GTR1 normal or a visible GGX normal.
//
// (the lobes as weighed by (1 - metallic)(1 - spec_trans) for diffuse, (1 -
// metallic) spec_trans for transmission). From the back, one that transmits
// reflects and refracts as a rough dielectric of 1 / eta, weighed by (1 -
// metallic) spec_trans; an opaque one is black there, as Mitsuba's (a twosided
// makes it two-sided). Mitsuba's own opaque principled evaluates its specular
// lobe from the back without ever sampling it there: its renders show such a
// back only where emitter sampling finds its highlights, which spbpm does not copy.
#pragma once
#include "materials/material.h"
#include "materials/microfacet.h"
#include "textures/texture.h"

namespace spbpm {

class Principled final : public Material {
public:
    /// The textured parameters, each a fraction (the luminance, clamped to [0, 1]) but base_color.
    struct Parameters {
        RgbTexture baseColor, roughness, anisotropic, metallic, specTrans, specTint, sheen, sheenTint, flatness, clearcoat,
            clearcoatGloss;
    };
    /// How often each lobe is sampled, relative to its weight (Mitsuba's sampling rates).
    struct SamplingRates {
        float diffuse = 1, specular = 1, clearcoat = 1;
    };

    Principled(Parameters parameters, float eta, SamplingRates rates, bool oneSided);
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Glossy; }
    /// Photons stay but where every point is a near-mirror metal, which a kernel would blur.
    bool keepsPhoton() const override { return keepsPhoton_; }
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

private:
    /// The parameters looked up at a hit.
    struct Lobes;
    Lobes lobesAt(const SurfaceHit& hit) const;
    struct LobeProbabilities {
        float diffuse = 0, clearcoat = 0, transmission = 0, reflection = 0;
    };
    LobeProbabilities probabilities(const Lobes& lobes, bool front, float fresnel) const;
    struct HalfVector {
        Vec3 m;
        bool reflection, front;  // front: o above the surface
        float eta;               // the index on i's side over o's, 1 for reflection's weighing
        float oh, ih;            // o . m, i . m
    };
    std::optional<HalfVector> halfVector(Vec3 o, Vec3 i) const;
    /// The frame wo and wi are measured in: the shading frame, turned towards wo when two-sided.
    Frame frameFor(const SurfaceHit& hit, Vec3 wo) const;
    bool joins(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const;
    /// f of the transport (refracted flux carries eta^2 more than radiance).
    Rgb evalLocal(const Lobes& lobes, Vec3 o, Vec3 i, Transport mode) const;
    float pdfLocal(const Lobes& lobes, Vec3 o, Vec3 i) const;

    Parameters parameters_;
    float eta_;
    SamplingRates rates_;
    bool oneSided_, transmits_, keepsPhoton_;
};

}  // namespace spbpm
