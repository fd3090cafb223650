#include "materials/principled.h"
#include <cmath>
#include "core/scene_node.h"
#include "core/warp.h"
#include "materials/fresnel.h"

namespace spbpm {
namespace {

/// Schlick's weight (1 - c)^5, c clamped to [0, 1].
float schlickWeight(float c) {
    const float m = std::clamp(1 - c, 0.0f, 1.0f);
    return m * m * m * m * m;
}

/// Schlick's Fresnel R0 + (1 - R0) S, S at the cosine on the optically thinner side
/// of an interface of relative index eta (Mitsuba's calc_schlick).
template <typename T>
T schlickFresnel(T r0, float cosThetaI, float eta) {
    const float etaIT = cosThetaI >= 0 ? eta : 1 / eta, etaTI = 1 / etaIT;
    const float cosThetaT = std::sqrt(std::max(0.0f, 1 - (1 - cosThetaI * cosThetaI) * etaTI * etaTI));
    const float w = schlickWeight(etaIT > 1 ? std::abs(cosThetaI) : cosThetaT);
    return r0 * (1 - w) + T(w);
}

/// Burley's GTR1 (Berry) distribution of the clearcoat's normals:
/// D(m) = (a^2 - 1) / (pi log(a^2) (1 + (a^2 - 1) cos^2 theta_m)).
float gtr1(float alpha, Vec3 m) {
    const float a2 = alpha * alpha;
    const float d = (a2 - 1) / (kPi * std::log(a2) * (1 + (a2 - 1) * m.z * m.z));
    return d * m.z > 1e-20f ? d : 0;
}

/// A GTR1 normal, of density D(m) cos theta_m.
Vec3 sampleGtr1(float alpha, Vec2 u) {
    const float a2 = alpha * alpha;
    const float cos2 = (1 - std::pow(a2, 1 - u.y)) / (1 - a2);
    const float sinTheta = std::sqrt(std::max(0.0f, 1 - cos2)), cosTheta = std::sqrt(std::max(0.0f, cos2));
    const float phi = 2 * kPi * u.x;
    return {std::cos(phi) * sinTheta, std::sin(phi) * sinTheta, cosTheta};
}

/// Smith's masking of v for the isotropic GGX of roughness alpha (the clearcoat's).
float smithGgx1(Vec3 v, Vec3 m, float alpha) {
    if (dot(v, m) * v.z <= 0) return 0;
    if (v.z == 1) return 1;
    const float cos2 = v.z * v.z, tan2 = (1 - cos2) / cos2;
    return 2 / (1 + std::sqrt(1 + alpha * alpha * tan2));
}

}  // namespace

struct Principled::Lobes {
    Rgb base;
    float roughness, metallic, specTint, sheen, sheenTint, flatness, clearcoat, clearcoatAlpha;
    MicrofacetDistribution specular;
    float pDiffuse, pClearcoat;  // the lobes' sampling probabilities; the main specular's is the rest

    /// base_color over its luminance (white where it is black): the tint of spec_tint and sheen_tint.
    Rgb tint() const {
        const float lum = luminance(base);
        return lum > 0 ? base / lum : Rgb(1);
    }
};

Principled::Principled(Parameters parameters, float eta, SamplingRates rates, bool oneSided)
    : parameters_(std::move(parameters)), eta_(eta), rates_(rates), oneSided_(oneSided) {
    const float r = parameters_.roughness.minimumLuminance();
    const float aspect = parameters_.anisotropic.isConstant() && parameters_.anisotropic.mean().r == 0 ? 1 : std::sqrt(0.1f);
    const bool mirrorMetal = parameters_.metallic.minimumLuminance() >= 1 && std::max(0.001f, r * r * aspect) < kPhotonRoughness;
    keepsPhoton_ = !mirrorMetal;
}

// Keys of the `principled` material:
// | key                               | default | range    | meaning                                                   |
// |-----------------------------------|---------|----------|-----------------------------------------------------------|
// | base_color                        | 0.5     | [0, 1]   | the colour, or a texture                                  |
// | roughness                         | 0.5     | [0, 1]   | of the main specular lobe (alpha = roughness^2), or a texture |
// | anisotropic                       | 0       | [0, 1]   | its anisotropy along u, or a texture                      |
// | metallic                          | 0       | [0, 1]   | the metallic share, or a texture                          |
// | specular                          | 0.5     | [0, 10]  | the dielectric's reflectance: eta = 2 / (1 - sqrt(0.08 specular)) - 1 |
// | eta                               | none    | (0, 100] | instead of specular: the dielectric's relative index      |
// | spec_tint                         | 0       | [0, 1]   | the share of the dielectric reflection tinted by base_color, or a texture |
// | sheen                             | 0       | [0, 1]   | the sheen lobe's weight, or a texture                     |
// | sheen_tint                        | 0       | [0, 1]   | the sheen's tint towards base_color, or a texture         |
// | flatness                          | 0       | [0, 1]   | the diffuse lobe's share of flat subsurface scattering, or a texture |
// | clearcoat                         | 0       | [0, 1]   | the clearcoat lobe's weight, or a texture                 |
// | clearcoat_gloss                   | 0       | [0, 1]   | its gloss (alpha from 0.1 to 0.001), or a texture         |
// | spec_trans                        | 0       | [0, 0]   | specular transmission: spbpm renders the opaque principled only |
// | diffuse_reflectance_sampling_rate | 1       | [0, inf) | how often the diffuse lobe is sampled, relative to its weight |
// | main_specular_sampling_rate       | 1       | [0, inf) | how often the main specular lobe is                       |
// | clearcoat_sampling_rate           | 1       | [0, inf) | how often the clearcoat lobe is                           |
// | one_sided                         | false   |          | black from the back (as Mitsuba's)                        |
std::unique_ptr<Material> Principled::create(const SceneNode& node) {
    const ValueRange fraction{0, 1};
    Parameters p{readRgbTexture(node.optionalChild("base_color"), Rgb(0.5f), fraction),
                 readRgbTexture(node.optionalChild("roughness"), Rgb(0.5f), fraction),
                 readRgbTexture(node.optionalChild("anisotropic"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("metallic"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("spec_tint"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("sheen"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("sheen_tint"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("flatness"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("clearcoat"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("clearcoat_gloss"), Rgb(0), fraction)};
    if (node.has("eta") && node.has("specular")) node.failAt("eta", "give eta or specular, not both");
    const double specular = node.getNumberIn("specular", 0.5, 0, 10);
    const double eta = node.has("eta") ? node.getNumberIn("eta", 1.5, 1e-6, 100) : 2 / (1 - std::sqrt(0.08 * specular)) - 1;
    if (node.getNumberIn("spec_trans", 0, 0, 1) != 0)
        node.failAt("spec_trans", "spbpm renders the opaque principled only: its specular transmission is not supported yet");
    SamplingRates rates;
    rates.diffuse = float(node.getNumberIn("diffuse_reflectance_sampling_rate", 1, 0, INFINITY));
    rates.specular = float(node.getNumberIn("main_specular_sampling_rate", 1, 0, INFINITY));
    rates.clearcoat = float(node.getNumberIn("clearcoat_sampling_rate", 1, 0, INFINITY));
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<Principled>(std::move(p), float(eta), rates, oneSided);
}

Principled::Lobes Principled::lobesAt(const SurfaceHit& hit) const {
    const Parameters& p = parameters_;
    const float roughness = p.roughness.fractionAt(hit), r2 = roughness * roughness;
    const float aspect = std::sqrt(1 - 0.9f * p.anisotropic.fractionAt(hit));
    const float metallic = p.metallic.fractionAt(hit), clearcoat = p.clearcoat.fractionAt(hit);
    // Mitsuba's weights: 1 - metallic, clearcoat / 4 and 1, each times its rate
    const float wDiffuse = (1 - metallic) * rates_.diffuse, wClearcoat = 0.25f * clearcoat * rates_.clearcoat;
    const float total = wDiffuse + wClearcoat + rates_.specular;
    const float gloss = p.clearcoatGloss.fractionAt(hit);
    return {p.baseColor.eval(hit),
            roughness,
            metallic,
            p.specTint.fractionAt(hit),
            p.sheen.fractionAt(hit),
            p.sheenTint.fractionAt(hit),
            p.flatness.fractionAt(hit),
            clearcoat,
            0.1f + gloss * (0.001f - 0.1f),
            MicrofacetDistribution(MicrofacetDistribution::Type::GGX, std::max(0.001f, r2 / aspect), std::max(0.001f, r2 * aspect)),
            total > 0 ? wDiffuse / total : 0,
            total > 0 ? wClearcoat / total : 0};
}

Frame Principled::frameFor(const SurfaceHit& hit, Vec3 wo) const {
    return hit.tangentFrame(oneSided_ ? hit.ns : faceForward(hit.ns, wo));
}

Rgb Principled::evalLocal(const Lobes& L, Vec3 o, Vec3 i) const {
    if (!(o.z > 0 && i.z > 0)) return Rgb(0);
    const Vec3 h = normalize(o + i);
    const float oh = dot(o, h), ih = dot(i, h);
    Rgb value(0);  // f cos_i
    // The main specular lobe: F_p D G / (4 cos_o)
    if (const float dielectric = fresnelDielectric(oh, eta_); dielectric > 0) {
        const float etaIT = oh >= 0 ? eta_ : 1 / eta_, r0 = (etaIT - 1) * (etaIT - 1) / ((etaIT + 1) * (etaIT + 1));
        const Rgb fresnel = (1 - L.metallic) * (1 - L.specTint) * Rgb(dielectric) + L.metallic * schlickFresnel(L.base, oh, eta_) +
                            (1 - L.metallic) * L.specTint * schlickFresnel(L.tint() * r0, oh, eta_);
        value += fresnel * (L.specular.D(h) * L.specular.G(o, i, h) / (4 * o.z));
    }
    if (L.clearcoat > 0)
        value += Rgb(0.25f * L.clearcoat * schlickFresnel(0.04f, oh, eta_) * gtr1(L.clearcoatAlpha, h) *
                     smithGgx1(o, h, 0.25f) * smithGgx1(i, h, 0.25f) * i.z);
    if (L.metallic < 1) {
        const float so = schlickWeight(i.z), si = schlickWeight(o.z);  // Mitsuba's Fo, Fi
        const float diffuse = (1 - 0.5f * si) * (1 - 0.5f * so);
        const float retro = 2 * L.roughness * ih * ih;
        const float lambertRetro = diffuse + retro * (so + si + so * si * (retro - 1));
        const float flat90 = retro / 2, flat = (1 + so * (flat90 - 1)) * (1 + si * (flat90 - 1));
        const float subsurface = 1.25f * (flat * (1 / (i.z + o.z) - 0.5f) + 0.5f);
        value += (1 - L.metallic) * i.z * kInvPi * (lambertRetro + L.flatness * (subsurface - lambertRetro)) * L.base;
        if (L.sheen > 0) {
            const Rgb sheenColour = Rgb(1) + L.sheenTint * (L.tint() - Rgb(1));
            value += L.sheen * (1 - L.metallic) * schlickWeight(std::abs(ih)) * i.z * sheenColour;
        }
    }
    return value / i.z;
}

float Principled::pdfLocal(const Lobes& L, Vec3 o, Vec3 i) const {
    if (!(o.z > 0 && i.z > 0)) return 0;
    const Vec3 h = normalize(o + i);
    const float jacobian = 1 / (4 * dot(i, h));  // d omega_h / d omega_i of a reflection
    const float pSpecular = 1 - L.pDiffuse - L.pClearcoat;
    return pSpecular * L.specular.pdfVisible(o, h) * jacobian + L.pDiffuse * cosineHemispherePdf(i.z) +
           L.pClearcoat * h.z * gtr1(L.clearcoatAlpha, h) * jacobian;
}

Rgb Principled::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return Rgb(0);
    const Frame frame = frameFor(hit, wo);
    return evalLocal(lobesAt(hit), frame.toLocal(wo), frame.toLocal(wi));
}

float Principled::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, oneSided_)) return 0;
    const Frame frame = frameFor(hit, wo);
    return pdfLocal(lobesAt(hit), frame.toLocal(wo), frame.toLocal(wi));
}

std::optional<BsdfSample> Principled::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport) const {
    if (oneSided_ && seenFromBack(hit, wo)) return std::nullopt;
    const Frame frame = frameFor(hit, wo);
    const Vec3 o = frame.toLocal(wo);
    if (!(o.z > 0)) return std::nullopt;
    const Lobes L = lobesAt(hit);
    Vec3 i;
    if (uLobe < L.pDiffuse) i = sampleCosineHemisphere(u);
    else if (uLobe < L.pDiffuse + L.pClearcoat) i = reflect(o, sampleGtr1(L.clearcoatAlpha, u));
    else i = reflect(o, L.specular.sampleVisible(o, u));
    const Vec3 wi = frame.toWorld(i);
    if (!(i.z > 0) || !sameSide(hit, wo, wi)) return std::nullopt;
    const float pdf = pdfLocal(L, o, i);
    if (!(pdf > 0)) return std::nullopt;
    return BsdfSample{wi, evalLocal(L, o, i) * (i.z / pdf), pdf, false};
}

}  // namespace spbpm
