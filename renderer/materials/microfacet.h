// Microfacet normal distributions (Walter et al. 2007, "Microfacet models for
// refraction through rough surfaces"), in the shading frame: z is the
// macro-surface normal, m a microfacet normal with m.z > 0. Isotropic, of
// roughness alpha (the RMS slope for Beckmann), as Mitsuba's:
//   Beckmann  D(m) = exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4)
//   GGX       D(m) = 1 / (pi alpha^2 cos^4 (1 + tan^2 / alpha^2)^2)
// with Smith's separable shadowing G(wi, wo, m) = G1(wi, m) G1(wo, m).
// Directions are sampled from the distribution of normals visible from wi,
//   D_wi(m) = G1(wi, m) max(0, wi . m) D(m) / cos theta_i
// (Heitz 2018 for GGX; for Beckmann, Heitz and d'Eon 2014's slope sampling with
// the slope's CDF inverted to convergence, so the density is exactly D_wi).
#pragma once
#include "core/enum_names.h"
#include "core/vector.h"
#include "materials/material.h"
#include "textures/texture.h"

namespace spbpm {

class MicrofacetDistribution {
public:
    enum class Type { Beckmann, GGX };
    static constexpr EnumNames<Type, 2> kTypeNames{{{{Type::Beckmann, "beckmann"}, {Type::GGX, "ggx"}}}};

    MicrofacetDistribution(Type type, float alpha);
    /// The keys every rough material takes (their tables list them).
    static MicrofacetDistribution read(const SceneNode& node);

    Type type() const { return type_; }
    float alpha() const { return alpha_; }
    /// The density of microfacet normals per unit projected area: the integral of
    /// D(m) cos theta_m over the hemisphere is 1.
    float D(Vec3 m) const;
    /// Smith's masking of direction v by microfacets of normal m (0 on their back).
    float G1(Vec3 v, Vec3 m) const;
    float G(Vec3 wi, Vec3 wo, Vec3 m) const { return G1(wi, m) * G1(wo, m); }
    /// A normal visible from wi (wi.z > 0), with density pdfVisible.
    Vec3 sampleVisible(Vec3 wi, Vec2 u) const;
    float pdfVisible(Vec3 wi, Vec3 m) const;

private:
    /// Smith's Lambda(v), whose G1 is 1 / (1 + Lambda).
    float lambda(Vec3 v) const;
    /// A slope (x, y) of the visible normals of the unit-roughness distribution,
    /// seen from cos theta_i (Heitz and d'Eon 2014, section 4).
    Vec2 sampleVisibleSlope(float cosThetaI, Vec2 u) const;

    Type type_;
    float alpha_;
};

/// A material whose lobes are microfacets: glossy, and keeping backward photons
/// from kPhotonRoughness on (a smoother one is near-specular). Its roughness may
/// be a texture (Mitsuba's eval_1: the luminance at the hit); then it keeps
/// photons only where the texture is rough everywhere, its least value deciding.
class MicrofacetMaterial : public Material {
public:
    explicit MicrofacetMaterial(MicrofacetDistribution distribution, RgbTexture alpha = {})
        : distribution_(distribution), alpha_(std::move(alpha)) {}
    Kind kind() const override { return Kind::Glossy; }
    bool keepsPhoton() const override {
        return (alpha_.isConstant() ? distribution_.alpha() : alpha_.minimumLuminance()) >= kPhotonRoughness;
    }
    /// The keys of a rough material whose alpha may be a texture (their tables list them).
    static std::pair<MicrofacetDistribution, RgbTexture> readTexturedRoughness(const SceneNode& node);

protected:
    /// The distribution at the hit: a textured roughness is looked up there.
    MicrofacetDistribution distributionAt(const SurfaceHit& hit) const {
        return alpha_.isConstant() ? distribution_ : MicrofacetDistribution(distribution_.type(), luminance(alpha_.eval(hit)));
    }

    MicrofacetDistribution distribution_;
    RgbTexture alpha_;  // a constant (distribution_'s alpha) when the roughness is not a texture
};

}  // namespace spbpm
