// Microfacet normal distributions (Walter et al. 2007, "Microfacet models for
// refraction through rough surfaces"), in the shading frame: z is the
// macro-surface normal, m a microfacet normal with m.z > 0, x the surface's u
// direction (SurfaceHit::tangentFrame). Of roughness alpha_u along x and
// alpha_v along y (the RMS slopes for Beckmann), as Mitsuba's: with
// s^2 = (m_x^2 / alpha_u^2 + m_y^2 / alpha_v^2) / m_z^2,
//   Beckmann  D(m) = exp(-s^2) / (pi alpha_u alpha_v cos^4)
//   GGX       D(m) = 1 / (pi alpha_u alpha_v cos^4 (1 + s^2)^2)
// with Smith's separable shadowing G(wi, wo, m) = G1(wi, m) G1(wo, m), Lambda
// that of the roughness in v's azimuth, sqrt(cos^2 phi alpha_u^2 + sin^2 phi alpha_v^2).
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

    MicrofacetDistribution(Type type, float alpha) : MicrofacetDistribution(type, alpha, alpha) {}
    MicrofacetDistribution(Type type, float alphaU, float alphaV);
    /// The keys every rough material takes (their tables list them).
    static MicrofacetDistribution read(const SceneNode& node);

    Type type() const { return type_; }
    float alphaU() const { return alphaU_; }
    float alphaV() const { return alphaV_; }
    bool isotropic() const { return alphaU_ == alphaV_; }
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
    float alphaU_, alphaV_;
};

/// A rough material's roughness: alpha_u and alpha_v, each a number or a texture
/// (Mitsuba's eval_1: the luminance at the hit), the same for an isotropic one.
struct Roughness {
    MicrofacetDistribution::Type type;
    RgbTexture alphaU, alphaV;

    Roughness(MicrofacetDistribution::Type t, RgbTexture u, RgbTexture v) : type(t), alphaU(std::move(u)), alphaV(std::move(v)) {}
    Roughness(MicrofacetDistribution d)  // NOLINT: a constant roughness is its distribution
        : Roughness(d.type(), Rgb(d.alphaU()), Rgb(d.alphaV())) {}

    /// `distribution`, and `alpha` or both of `alpha_u` and `alpha_v` (the rough
    /// materials' tables list them).
    static Roughness read(const SceneNode& node);
    /// The distribution at the hit, its textures looked up there.
    MicrofacetDistribution at(const SurfaceHit& hit) const {
        return MicrofacetDistribution(type, luminance(alphaU.eval(hit)), luminance(alphaV.eval(hit)));
    }
    /// The least roughness anywhere, in either direction.
    float minimum() const { return std::min(alphaU.minimumLuminance(), alphaV.minimumLuminance()); }
};

/// A material whose lobes are microfacets: glossy, and keeping backward photons
/// where it is rough everywhere, its least roughness (of a texture, in either
/// direction) at least kPhotonRoughness; a smoother one is near-specular.
class MicrofacetMaterial : public Material {
public:
    explicit MicrofacetMaterial(Roughness roughness) : roughness_(std::move(roughness)) {}
    Kind kind() const override { return Kind::Glossy; }
    bool keepsPhoton() const override { return roughness_.minimum() >= kPhotonRoughness; }

protected:
    /// The distribution at the hit, in the frame frameAt gives.
    MicrofacetDistribution distributionAt(const SurfaceHit& hit) const { return roughness_.at(hit); }
    /// The local frame of normal n (ns or -ns), its x along the surface's u.
    static Frame frameAt(const SurfaceHit& hit, Vec3 n) { return hit.tangentFrame(n); }

    Roughness roughness_;
};

}  // namespace spbpm
