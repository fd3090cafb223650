#include "materials/principled.h"
#include <cmath>
#include <optional>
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

/// A parameter that is 0 everywhere: its lobe is off.
bool isZero(const RgbTexture& t) { return t.isConstant() && t.mean().r == 0; }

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
    float roughness, metallic, specTrans, specTint, sheen, sheenTint, flatness, clearcoat, clearcoatAlpha;
    MicrofacetDistribution specular;

    float diffuseWeight() const { return (1 - metallic) * (1 - specTrans); }  // Mitsuba's brdf
    float transmissionWeight() const { return (1 - metallic) * specTrans; }   // Mitsuba's bsdf

    /// base_color over its luminance (white where it is black): the tint of spec_tint and sheen_tint.
    Rgb tint() const {
        const float lum = luminance(base);
        return lum > 0 ? base / lum : Rgb(1);
    }
};

Principled::Principled(Parameters parameters, float eta, SamplingRates rates, bool oneSided)
    : parameters_(std::move(parameters)), eta_(eta), rates_(rates), oneSided_(oneSided),
      transmits_(!isZero(parameters_.specTrans)) {
    // without a diffuse lobe anywhere (all metal, or all transmission) and smooth, a near-specular surface
    const float r = parameters_.roughness.minimumLuminance();
    const float aspect = isZero(parameters_.anisotropic) ? 1 : std::sqrt(0.1f);
    const bool noDiffuse = parameters_.metallic.minimumLuminance() >= 1 || parameters_.specTrans.minimumLuminance() >= 1;
    keepsPhoton_ = !(noDiffuse && std::max(0.001f, r * r * aspect) < kPhotonRoughness);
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
// | spec_trans                        | 0       | [0, 1]   | the share of specular transmission (a rough dielectric), or a texture |
// | diffuse_reflectance_sampling_rate | 1       | [0, inf) | how often the diffuse lobe is sampled, relative to its weight |
// | main_specular_sampling_rate       | 1       | [0, inf) | how often the main specular lobe is                       |
// | clearcoat_sampling_rate           | 1       | [0, inf) | how often the clearcoat lobe is                           |
// | one_sided                         | false   |          | black from the back (as Mitsuba's); one that transmits always has a front and a back |
std::unique_ptr<Material> Principled::create(const SceneNode& node) {
    const ValueRange fraction{0, 1};
    Parameters p{readRgbTexture(node.optionalChild("base_color"), Rgb(0.5f), fraction),
                 readRgbTexture(node.optionalChild("roughness"), Rgb(0.5f), fraction),
                 readRgbTexture(node.optionalChild("anisotropic"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("metallic"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("spec_trans"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("spec_tint"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("sheen"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("sheen_tint"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("flatness"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("clearcoat"), Rgb(0), fraction),
                 readRgbTexture(node.optionalChild("clearcoat_gloss"), Rgb(0), fraction)};
    if (node.has("eta") && node.has("specular")) node.failAt("eta", "give eta or specular, not both");
    // As Mitsuba's, one that transmits never has eta 1 (nor specular 0), where
    // refraction has no half vector: 1.001 (and 1e-3) instead.
    const bool transmits = !isZero(p.specTrans);
    double specular = node.getNumberIn("specular", 0.5, 0, 10);
    if (transmits && specular == 0) specular = 1e-3;
    double eta = node.has("eta") ? node.getNumberIn("eta", 1.5, 1e-6, 100) : 2 / (1 - std::sqrt(0.08 * specular)) - 1;
    if (transmits && eta == 1) eta = 1.001;
    SamplingRates rates;
    rates.diffuse = float(node.getNumberIn("diffuse_reflectance_sampling_rate", 1, 0, INFINITY));
    rates.specular = float(node.getNumberIn("main_specular_sampling_rate", 1, 0, INFINITY));
    rates.clearcoat = float(node.getNumberIn("clearcoat_sampling_rate", 1, 0, INFINITY));
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    if (transmits && node.has("one_sided") && !oneSided)
        node.failAt("one_sided", "a principled that transmits (spec_trans) has a front and a back: it cannot be two-sided");
    return std::make_unique<Principled>(std::move(p), float(eta), rates, oneSided);
}

Principled::Lobes Principled::lobesAt(const SurfaceHit& hit) const {
    const Parameters& p = parameters_;
    const float roughness = p.roughness.fractionAt(hit), r2 = roughness * roughness;
    const float aspect = std::sqrt(1 - 0.9f * p.anisotropic.fractionAt(hit));
    const float gloss = p.clearcoatGloss.fractionAt(hit);
    return {p.baseColor.eval(hit),
            roughness,
            p.metallic.fractionAt(hit),
            p.specTrans.fractionAt(hit),
            p.specTint.fractionAt(hit),
            p.sheen.fractionAt(hit),
            p.sheenTint.fractionAt(hit),
            p.flatness.fractionAt(hit),
            p.clearcoat.fractionAt(hit),
            0.1f + gloss * (0.001f - 0.1f),
            MicrofacetDistribution(MicrofacetDistribution::Type::GGX, std::max(0.001f, r2 / aspect), std::max(0.001f, r2 * aspect))};
}

/// Mitsuba's lobe probabilities: on the front, the diffuse, clearcoat and main
/// specular lobes in proportion to their weights and rates, the specular one split
/// into transmission (its weight times 1 - F) and reflection; from the back,
/// reflection F and transmission 1 - F, F at the main specular lobe's microfacet.
Principled::LobeProbabilities Principled::probabilities(const Lobes& L, bool front, float fresnel) const {
    LobeProbabilities p;
    if (front) {
        p.diffuse = L.diffuseWeight() * rates_.diffuse;
        p.clearcoat = 0.25f * L.clearcoat * rates_.clearcoat;
        p.transmission = transmits_ ? rates_.specular * L.transmissionWeight() * (1 - fresnel) : 0;
        p.reflection = rates_.specular * (1 - L.transmissionWeight() * (1 - fresnel));
    } else {
        p.transmission = transmits_ ? 1 - fresnel : 0;
        p.reflection = fresnel;
    }
    const float total = p.diffuse + p.clearcoat + p.transmission + p.reflection;
    if (!(total > 0)) return {};
    return {p.diffuse / total, p.clearcoat / total, p.transmission / total, p.reflection / total};
}

Frame Principled::frameFor(const SurfaceHit& hit, Vec3 wo) const {
    return hit.tangentFrame(oneSided_ || transmits_ ? hit.ns : faceForward(hit.ns, wo));
}

/// The microfacet that joins o and i (z >= 0): their half vector, refraction's
/// weighing i by the index on its side over o's; empty where a direction lies on
/// the wrong side of it (Mitsuba's mac_mic_compatibility).
std::optional<Principled::HalfVector> Principled::halfVector(Vec3 o, Vec3 i) const {
    if (o.z == 0 || i.z == 0) return std::nullopt;
    const bool front = o.z > 0, reflection = o.z * i.z > 0;
    const float eta = front ? eta_ : 1 / eta_;  // Mitsuba's eta_path
    Vec3 h = normalize(o + i * (reflection ? 1 : eta));
    if (h.z < 0) h = -h;
    const float side = front ? 1 : -1, oh = dot(o, h), ih = dot(i, h);
    if (!(oh * side > 0) || !(reflection ? ih * side > 0 : ih * side < 0)) return std::nullopt;
    return HalfVector{h, reflection, front, eta, oh, ih};
}

Rgb Principled::evalLocal(const Lobes& L, Vec3 o, Vec3 i, Transport mode) const {
    const auto half = halfVector(o, i);
    if (!half || (!transmits_ && !half->front)) return Rgb(0);
    const HalfVector& h = *half;
    const float dielectric = fresnelDielectric(h.oh, eta_), DG = L.specular.D(h.m) * L.specular.G(o, i, h.m);
    Rgb value(0);  // f |cos_i|
    if (!h.reflection) {
        // (1 - F) D G eta^2 |o.h| |i.h| / (|cos_o| (o.h + eta i.h)^2), for radiance over eta^2
        const float scale = mode == Transport::Radiance ? 1 / (h.eta * h.eta) : 1, denominator = h.oh + h.eta * h.ih;
        if (L.transmissionWeight() > 0 && dielectric < 1)
            value += Rgb(std::sqrt(L.base.r), std::sqrt(L.base.g), std::sqrt(L.base.b)) *
                     (L.transmissionWeight() * std::abs(scale * (1 - dielectric) * DG * h.eta * h.eta * h.oh * h.ih /
                                                        (o.z * denominator * denominator)));
        return value / std::abs(i.z);
    }
    // The main specular lobe: F_p D G / (4 cos_o); from the back the dielectric's alone
    if (dielectric > 0) {
        Rgb fresnel = Rgb(L.transmissionWeight() * dielectric);
        if (h.front) {
            // on the front o . h > 0 (halfVector): Schlick's R0 of eta itself
            const float r0 = (eta_ - 1) * (eta_ - 1) / ((eta_ + 1) * (eta_ + 1));
            fresnel = (1 - L.metallic) * (1 - L.specTint) * Rgb(dielectric) + L.metallic * schlickFresnel(L.base, h.oh, eta_) +
                      (1 - L.metallic) * L.specTint * schlickFresnel(L.tint() * r0, h.oh, eta_);
        }
        value += fresnel * (DG / (4 * std::abs(o.z)));
    }
    if (!h.front) return value / std::abs(i.z);
    if (L.clearcoat > 0)
        value += Rgb(0.25f * L.clearcoat * schlickFresnel(0.04f, h.oh, eta_) * gtr1(L.clearcoatAlpha, h.m) *
                     smithGgx1(o, h.m, 0.25f) * smithGgx1(i, h.m, 0.25f) * i.z);
    if (L.diffuseWeight() > 0) {
        const float so = schlickWeight(i.z), si = schlickWeight(o.z);  // Mitsuba's Fo, Fi
        const float diffuse = (1 - 0.5f * si) * (1 - 0.5f * so);
        const float retro = 2 * L.roughness * h.ih * h.ih;
        const float lambertRetro = diffuse + retro * (so + si + so * si * (retro - 1));
        const float flat90 = retro / 2, flat = (1 + so * (flat90 - 1)) * (1 + si * (flat90 - 1));
        const float subsurface = 1.25f * (flat * (1 / (i.z + o.z) - 0.5f) + 0.5f);
        value += L.diffuseWeight() * i.z * kInvPi * (lambertRetro + L.flatness * (subsurface - lambertRetro)) * L.base;
        if (L.sheen > 0) {
            const Rgb sheenColour = Rgb(1) + L.sheenTint * (L.tint() - Rgb(1));
            value += L.sheen * (1 - L.metallic) * schlickWeight(std::abs(h.ih)) * i.z * sheenColour;
        }
    }
    return value / i.z;
}

float Principled::pdfLocal(const Lobes& L, Vec3 o, Vec3 i) const {
    const auto half = halfVector(o, i);
    if (!half || (!transmits_ && !half->front)) return 0;
    const HalfVector& h = *half;
    const LobeProbabilities p = probabilities(L, h.front, fresnelDielectric(h.oh, eta_));
    const float visible = L.specular.pdfVisible(h.front ? o : -o, h.m);
    if (!h.reflection) {
        const float denominator = h.oh + h.eta * h.ih;
        return p.transmission * visible * std::abs(h.eta * h.eta * h.ih / (denominator * denominator));
    }
    const float jacobian = 1 / std::abs(4 * h.ih);  // d omega_h / d omega_i of a reflection
    return p.reflection * visible * jacobian + p.diffuse * cosineHemispherePdf(i.z) +
           p.clearcoat * h.m.z * gtr1(L.clearcoatAlpha, h.m) * jacobian;
}

/// Whether the geometric surface agrees: no reflection through it, no refraction off it.
bool Principled::joins(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!transmits_) return reflectsBetween(hit, wo, wi, oneSided_);
    return (dot(wo, hit.ng) * dot(wi, hit.ng) > 0) == (dot(wo, hit.ns) * dot(wi, hit.ns) > 0);
}

Rgb Principled::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!joins(hit, wo, wi)) return Rgb(0);
    const Frame frame = frameFor(hit, wo);
    return evalLocal(lobesAt(hit), frame.toLocal(wo), frame.toLocal(wi), Transport::Radiance);
}

float Principled::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!joins(hit, wo, wi)) return 0;
    const Frame frame = frameFor(hit, wo);
    return pdfLocal(lobesAt(hit), frame.toLocal(wo), frame.toLocal(wi));
}

std::optional<BsdfSample> Principled::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const {
    if (oneSided_ && !transmits_ && seenFromBack(hit, wo)) return std::nullopt;
    const Frame frame = frameFor(hit, wo);
    const Vec3 o = frame.toLocal(wo);
    const bool front = o.z > 0;
    const Lobes L = lobesAt(hit);
    if (o.z == 0 || (!front && !(transmits_ && L.transmissionWeight() > 0))) return std::nullopt;
    const Vec3 m = L.specular.sampleVisible(front ? o : -o, u);
    const LobeProbabilities p = probabilities(L, front, fresnelDielectric(dot(o, m), eta_));
    Vec3 i;
    const bool refraction = uLobe >= p.diffuse + p.clearcoat && uLobe < p.diffuse + p.clearcoat + p.transmission;
    if (uLobe < p.diffuse) {
        i = sampleCosineHemisphere(u);
    } else if (uLobe < p.diffuse + p.clearcoat) {
        i = reflect(o, sampleGtr1(L.clearcoatAlpha, u));
    } else if (refraction) {
        const auto t = refract(o, m, eta_);
        if (!t) return std::nullopt;
        i = t->wt;
    } else {
        i = reflect(o, m);
    }
    // A reflection that went through the surface, or a refraction that did not, is no sample
    if ((o.z * i.z < 0) != refraction) return std::nullopt;
    const Vec3 wi = frame.toWorld(i);
    if (!joins(hit, wo, wi)) return std::nullopt;
    const float pdf = pdfLocal(L, o, i);
    if (!(pdf > 0)) return std::nullopt;
    return BsdfSample{wi, evalLocal(L, o, i, mode) * (std::abs(i.z) / pdf), pdf, false};
}

}  // namespace spbpm
