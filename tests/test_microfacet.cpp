// The microfacet distributions and the rough materials built on them, the
// materials of two parts (smooth plastic, mask) and normal maps: the
// distributions' normalizations, visible-normal sampling and each BSDF's
// sampling against its pdf (chi-square), their weights, energy and reciprocity.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include "temp_dir.h"

#include "chi_square.h"
#include "core/scene_error.h"
#include "core/scene_node.h"
#include "core/frame.h"
#include "core/random.h"
#include "materials/blend_bsdf.h"
#include "materials/bump_map.h"
#include "materials/conductor.h"
#include "materials/diffuse.h"
#include "materials/fresnel.h"
#include "materials/mask.h"
#include "materials/microfacet.h"
#include "materials/normal_map.h"
#include "materials/principled.h"
#include "materials/rough_conductor.h"
#include "materials/rough_dielectric.h"
#include "materials/rough_plastic.h"
#include "materials/smooth_plastic.h"

using namespace spbpm;
using Type = MicrofacetDistribution::Type;

namespace {

constexpr size_t kSamples = 1000000;
// The number of chi-square tests in this file that must accept (keep it current):
// each runs at the Sidak-corrected level, so that all together reject a correct
// sampler with probability 0.01.
constexpr int kChi2Tests = 41;
const double kAlpha = chi2::sidakAlpha(0.01, kChi2Tests);

Vec3 direction(double cosTheta, double phi) {
    const double s = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
    return {float(s * std::cos(phi)), float(s * std::sin(phi)), float(cosTheta)};
}

/// The integral of g over the sphere (or the upper hemisphere), by the midpoint
/// rule in theta and phi: fine enough in theta for lobes of roughness 0.05.
double integrate(const std::function<double(Vec3)>& g, bool upperOnly = false) {
    const int nTheta = 3000, nPhi = 360;
    const double thetaMax = upperOnly ? M_PI / 2 : M_PI, dTheta = thetaMax / nTheta, dPhi = 2 * M_PI / nPhi;
    double sum = 0;
    for (int i = 0; i < nTheta; ++i) {
        const double theta = (i + 0.5) * dTheta, s = std::sin(theta);
        for (int j = 0; j < nPhi; ++j) sum += g(direction(std::cos(theta), (j + 0.5) * dPhi)) * s;
    }
    return sum * dTheta * dPhi;
}

SurfaceHit hitWith(Vec3 ng, Vec3 ns) {
    SurfaceHit h;
    h.ng = normalize(ng);
    h.ns = normalize(ns);
    h.offsetScale = 1e-4f;
    return h;
}

struct Check {
    size_t badPdf = 0, badWeight = 0;
};

/// Chi-square of a material's sample() against its pdf(), and its weights
/// against eval |cos| / pdf. With deltaLobes, the samples of delta lobes count
/// in the outside cell, which expects 1 minus the pdf's integral: their share.
void checkSampling(const Material& material, const SurfaceHit& hit, Vec3 wo, Transport mode, uint64_t seed,
                   bool deltaLobes = false) {
    Check c;
    // the density of the transport's sampling (a normal map's differs for importance)
    auto pdf = [&](Vec3 w) { return mode == Transport::Importance ? material.importancePdf(hit, wo, w) : material.pdf(hit, wo, w); };
    auto sample = [&](Rng& rng) -> std::optional<Vec3> {
        const float uLobe = rng.uniform();
        const Vec2 u{rng.uniform(), rng.uniform()};
        auto s = material.sample(hit, wo, uLobe, u, mode);
        if (!s) return std::nullopt;
        if (s->specular && deltaLobes) return std::nullopt;
        if (s->specular || !(std::abs(s->pdf - pdf(s->wi)) <= 2e-3f * s->pdf)) ++c.badPdf;
        if (mode == Transport::Radiance) {
            const Rgb expect = material.eval(hit, wo, s->wi) * (std::abs(dot(s->wi, hit.ns)) / s->pdf);
            if (!(std::abs(expect.g - s->weight.g) <= 2e-3f * std::max(expect.g, 1e-3f))) ++c.badWeight;
        }
        return s->wi;
    };
    REQUIRE_CHI2(chi2::testDirections(kSamples, Frame(hit.ng), -1, sample, pdf, seed, 40, 80));
    CHECK(c.badPdf == 0);
    CHECK(c.badWeight == 0);
}

struct Albedo {
    double mc, standardError, quadrature;
};

/// The albedo two ways: the mean sample weight (with its standard error), and
/// the quadrature of f |cos| (over half vectors for reflection only).
Albedo albedo(const Material& material, const SurfaceHit& hit, Vec3 wo, bool halfVectors) {
    Rng rng(7);
    double sum = 0, sum2 = 0;
    const int n = 400000;
    for (int k = 0; k < n; ++k) {
        const float uLobe = rng.uniform();
        const Vec2 u{rng.uniform(), rng.uniform()};
        if (auto s = material.sample(hit, wo, uLobe, u, Transport::Radiance)) {
            sum += s->weight.g;
            sum2 += double(s->weight.g) * s->weight.g;
        }
    }
    const double mean = sum / n, standardError = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    // A lobe too narrow for the grid of directions (near-specular, grazing) is
    // smooth over half vectors: reflection's wi = reflect(wo, m) has Jacobian
    // dwi / dm = 4 |wo . m|.
    const double quadrature =
        halfVectors ? integrate([&](Vec3 m) {
            const Vec3 wi = reflect(wo, m);
            return double(material.eval(hit, wo, wi).g) * std::abs(dot(wi, hit.ns)) * 4 * std::abs(dot(wo, m));
        }, true)
                    : integrate([&](Vec3 wi) { return double(material.eval(hit, wo, wi).g) * std::abs(dot(wi, hit.ns)); });
    return {mean, standardError, quadrature};
}

}  // namespace

TEST_CASE("microfacet: D is a density of projected area, and visible normals integrate to 1", "[microfacet]") {
    for (Type type : {Type::Beckmann, Type::GGX})
        for (auto [alpha, alphaV] : {std::pair{0.05f, 0.05f}, {0.3f, 0.3f}, {1.0f, 1.0f}, {0.1f, 0.5f}, {0.9f, 0.2f}}) {
            INFO("type " << int(type) << ", alpha_u " << alpha << ", alpha_v " << alphaV);
            const MicrofacetDistribution d(type, alpha, alphaV);
            CHECK(integrate([&](Vec3 m) { return double(d.D(m)) * m.z; }, true) == Approx(1).epsilon(2e-3));
            // Smith's Lambda is exact when the visible normals' density integrates to 1.
            for (double cosTheta : {1.0, 0.7, 0.3, 0.05}) {
                INFO("cos theta_i " << cosTheta);
                const Vec3 wi = direction(cosTheta, 0.4);
                CHECK(integrate([&](Vec3 m) { return double(d.pdfVisible(wi, m)); }, true) == Approx(1).epsilon(3e-3));
            }
        }
}

TEST_CASE("microfacet: visible normals follow pdfVisible", "[microfacet][chi2]") {
    struct Case {
        float alphaU, alphaV;
        double cosTheta;
    };
    for (Type type : {Type::Beckmann, Type::GGX})
        for (const Case c : {Case{0.3f, 0.3f, 0.8}, {0.6f, 0.6f, 0.2}, {1.2f, 1.2f, 0.99}, {0.15f, 0.7f, 0.4}}) {
            const auto [alpha, alphaV, cosTheta] = c;
            INFO("type " << int(type) << ", alpha_u " << alpha << ", alpha_v " << alphaV << ", cos theta_i " << cosTheta);
            const MicrofacetDistribution d(type, alpha, alphaV);
            const Vec3 wi = direction(cosTheta, 1.1);
            auto sample = [&](Rng& rng) -> std::optional<Vec3> {
                const float a = rng.uniform();
                return d.sampleVisible(wi, {a, rng.uniform()});
            };
            REQUIRE_CHI2(chi2::testDirections(kSamples, Frame(Vec3(0, 0, 1)), 0, sample, [&](Vec3 m) { return d.pdfVisible(wi, m); }));
        }
}

TEST_CASE("rough conductor: sample() follows pdf(), weight f |cos| / pdf, both sides and tilted normals",
          "[microfacet][chi2]") {
    const ConductorReflectance gold{Rgb(0.9f), true, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f)};
    const Vec3 ng = normalize(Vec3(0.2f, -0.3f, 0.9f)), tilted = normalize(ng + Vec3(0.2f, 0.1f, 0));
    struct Case {
        Type type;
        float alpha;
        Vec3 ns, wo;
    };
    const Case cases[] = {
        {Type::GGX, 0.3f, ng, normalize(Vec3(0.5f, 0.1f, 0.6f))},
        {Type::Beckmann, 0.5f, tilted, normalize(Vec3(-0.3f, 0.4f, 0.7f))},
        {Type::GGX, 0.8f, ng, normalize(Vec3(0.1f, 0.6f, -0.5f))},  // from the back (two-sided)
    };
    uint64_t seed = 11;
    for (const Case& c : cases) {
        INFO("type " << int(c.type) << ", alpha " << c.alpha);
        const RoughConductor metal(MicrofacetDistribution(c.type, c.alpha), gold);
        checkSampling(metal, hitWith(ng, c.ns), c.wo, Transport::Radiance, seed++);
    }
}

TEST_CASE("rough dielectric: sample() follows pdf(), weight f |cos| / pdf, from either side, for radiance and flux",
          "[microfacet][chi2]") {
    const Vec3 ng = normalize(Vec3(-0.1f, 0.2f, 0.95f)), tilted = normalize(ng + Vec3(-0.15f, 0, 0.1f));
    struct Case {
        Type type;
        float alpha, eta;
        Vec3 ns, wo;
        Transport mode;
    };
    const Case cases[] = {
        {Type::GGX, 0.3f, 1.5f, ng, normalize(Vec3(0.5f, 0.1f, 0.6f)), Transport::Radiance},
        {Type::Beckmann, 0.4f, 1.5f, ng, normalize(Vec3(0.3f, -0.2f, -0.7f)), Transport::Radiance},  // from inside
        {Type::GGX, 0.6f, 1.33f, tilted, normalize(Vec3(-0.6f, 0.2f, 0.4f)), Transport::Radiance},
        {Type::Beckmann, 0.25f, 1.5f, ng, normalize(Vec3(0.75f, 0.1f, -0.3f)), Transport::Importance},  // near TIR
        {Type::GGX, 0.5f, 0.7f, ng, normalize(Vec3(0.2f, 0.3f, 0.8f)), Transport::Importance},  // denser outside
    };
    uint64_t seed = 21;
    for (const Case& c : cases) {
        INFO("type " << int(c.type) << ", alpha " << c.alpha << ", eta " << c.eta);
        const RoughDielectric glass(MicrofacetDistribution(c.type, c.alpha), DielectricInterface{c.eta, Rgb(1), Rgb(0.8f)});
        checkSampling(glass, hitWith(ng, c.ns), c.wo, c.mode, seed++);
    }
}

TEST_CASE("rough plastic: sample() follows pdf(), weight f |cos| / pdf, both sides", "[microfacet][chi2]") {
    const Vec3 ng = normalize(Vec3(0.1f, 0.1f, 0.95f)), tilted = normalize(ng + Vec3(0.1f, -0.15f, 0));
    const RoughPlastic ggx(MicrofacetDistribution(Type::GGX, 0.2f), {1.49f, Rgb(0.7f, 0.4f, 0.2f), Rgb(1), false});
    const RoughPlastic beckmann(MicrofacetDistribution(Type::Beckmann, 0.4f), {1.6f, Rgb(0.3f), Rgb(0.8f), true});
    checkSampling(ggx, hitWith(ng, ng), normalize(Vec3(0.6f, 0.2f, 0.5f)), Transport::Radiance, 31);
    checkSampling(beckmann, hitWith(ng, tilted), normalize(Vec3(-0.2f, 0.3f, -0.8f)), Transport::Radiance, 32);
}

namespace {

/// A weight of 0.25 left of u = 1/2, 0.8 right of it.
class HalfAndHalf final : public Texture {
public:
    Rgb eval(Vec2 uv) const override { return uv.x < 0.5f ? Rgb(0.25f) : Rgb(0.8f); }
    Rgb mean() const override { return Rgb(0.525f); }
    float minimumLuminance() const override { return 0.25f; }
};

}  // namespace

TEST_CASE("blendbsdf: sample() follows the mixture's pdf(), weight f |cos| / pdf, at each weight", "[microfacet][chi2]") {
    const Vec3 ng = normalize(Vec3(0.1f, -0.1f, 0.95f));
    const ConductorReflectance gold{Rgb(0.9f), true, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f)};
    const BlendBsdf blend(std::make_unique<Diffuse>(Rgb(0.6f, 0.5f, 0.4f)),
                          std::make_unique<RoughConductor>(MicrofacetDistribution(Type::GGX, 0.25f), gold),
                          RgbTexture(std::make_shared<HalfAndHalf>()));
    SurfaceHit left = hitWith(ng, ng), right = left;
    left.uv = {0.2f, 0.5f};
    right.uv = {0.7f, 0.5f};
    checkSampling(blend, left, normalize(Vec3(0.4f, 0.2f, 0.6f)), Transport::Radiance, 41);
    checkSampling(blend, right, normalize(Vec3(-0.3f, 0.1f, 0.8f)), Transport::Radiance, 42);
    CHECK(blend.kind() == Material::Kind::Glossy);
    CHECK_FALSE(blend.keepsPhoton());  // GGX 0.25 passes the path on
}

TEST_CASE("blendbsdf: white furnace: the albedo is the blend of the albedos", "[microfacet][furnace]") {
    const ConductorReflectance mirror{Rgb(1), false, Rgb(0), Rgb(0)};
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    const Vec3 wo = direction(0.5, 0.3);
    const RoughConductor metal(MicrofacetDistribution(Type::Beckmann, 0.6f), mirror);
    const float w = 0.35f;
    const BlendBsdf blend(std::make_unique<Diffuse>(Rgb(1)), std::make_unique<RoughConductor>(MicrofacetDistribution(Type::Beckmann, 0.6f), mirror),
                          Rgb(w));
    const auto [mcMetal, seMetal, quadMetal] = albedo(metal, hit, wo, false);
    const auto [mc, se, quadrature] = albedo(blend, hit, wo, false);
    const double expected = (1 - w) * 1.0 + w * quadMetal;
    CHECK(se < 1.5e-3);
    CHECK(std::abs(mc - expected) < 4 * se + 2e-4);
    CHECK(std::abs(quadrature - expected) < 2e-3);
    CHECK(mc <= 1.0);
}

TEST_CASE("rough plastic: the coat's tables: smooth Fresnel in the limit, light kept at most 1", "[microfacet]") {
    // A nearly smooth coat transmits 1 - F, and reflects from inside the diffuse
    // light's Fresnel average 2 int F(mu, 1 / eta) mu dmu (to the 64-point mean's accuracy).
    const float eta = 1.49f;
    const RoughPlastic smooth(MicrofacetDistribution(Type::GGX, 0.005f), {eta, Rgb(0.5f), Rgb(1), false});
    for (float mu : {0.95f, 0.6f, 0.3f}) CHECK(smooth.coatTransmittance(mu) == Approx(1 - fresnelDielectric(mu, eta)).margin(2e-3));
    double fdr = 0;
    for (int k = 0; k < 100000; ++k) {
        const double mu = (k + 0.5) / 100000;
        fdr += 2 * fresnelDielectric(float(mu), 1 / eta) * mu / 100000;
    }
    CHECK(smooth.internalReflectance() == Approx(fdr).epsilon(0.02));
    // A white plastic keeps what the coat's masking spares, much less than 1 at
    // high roughness: Mitsuba 3.9.1's roughplastic keeps, at cos theta_o 0.9, 0.5
    // and 0.2 (eta 1.49, 4 M samples each), the albedos below.
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    struct Case {
        Type type;
        float alpha;
        std::array<double, 3> mitsuba;
    };
    for (const Case& c : {Case{Type::Beckmann, 0.1f, {0.968, 0.9695, 0.9483}}, Case{Type::Beckmann, 0.5f, {0.7415, 0.7254, 0.7321}},
                          Case{Type::GGX, 0.1f, {0.9098, 0.9081, 0.8845}}, Case{Type::GGX, 0.5f, {0.5393, 0.5034, 0.4514}}}) {
        const RoughPlastic white(MicrofacetDistribution(c.type, c.alpha), {eta, Rgb(1), Rgb(1), false});
        const double cosines[] = {0.9, 0.5, 0.2};
        for (int k = 0; k < 3; ++k) {
            INFO("type " << int(c.type) << ", alpha " << c.alpha << ", cos theta_o " << cosines[k]);
            const auto [mc, se, quadrature] = albedo(white, hit, direction(cosines[k], 0.3), false);
            CHECK(se < 1.5e-3);
            CHECK(std::abs(mc - quadrature) < 4 * se + 3e-3);
            CHECK(std::abs(mc - c.mitsuba[size_t(k)]) < 4 * se + 3e-3);  // Mitsuba's own approximations aside
            CHECK(mc < 1.0);
        }
    }
}

TEST_CASE("rough materials: white furnace: the albedo is what single scattering keeps, never more than 1",
          "[microfacet][furnace]") {
    const ConductorReflectance mirror{Rgb(1), false, Rgb(0), Rgb(0)};
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    for (Type type : {Type::Beckmann, Type::GGX}) {
        for (float alpha : {0.05f, 0.3f, 1.0f})
            for (double cosTheta : {0.9, 0.4, 0.1}) {
                INFO("conductor: type " << int(type) << ", alpha " << alpha << ", cos theta_o " << cosTheta);
                const RoughConductor metal(MicrofacetDistribution(type, alpha), mirror);
                const auto [mc, se, quadrature] = albedo(metal, hit, direction(cosTheta, 0.3), true);
                // Every microfacet a mirror: 1 - albedo is the light lost to masking,
                // which grows with roughness. Mitsuba 3.9.1's roughconductor keeps, for
                // cos theta_o 0.9, 0.4 and 0.1: Beckmann 0.3: 0.9946, 0.9068, 0.9316,
                // 1: 0.5251, 0.7987, 0.9019; GGX 0.3: 0.867, 0.8085, 0.842; 1: 0.3227,
                // 0.4379, 0.5575 (2 M samples each, its own Smith approximations).
                CHECK(se < 1.5e-3);
                CHECK(std::abs(mc - quadrature) < 4 * se + 2e-4);
                CHECK(mc <= 1.0);
                if (alpha < 0.1f && cosTheta > 0.3) CHECK(mc > 0.98);
                if (alpha == 1.0f) CHECK(mc < 0.97);
            }
        for (double cosTheta : {0.9, 0.3, -0.5}) {
            INFO("dielectric: type " << int(type) << ", cos theta_o " << cosTheta);
            // Transmission's radiance carries 1 / eta^2; the flux the BSDF keeps
            // (its importance albedo) is at most 1.
            const RoughDielectric glass(MicrofacetDistribution(type, 0.4f), DielectricInterface{1.5f, Rgb(1), Rgb(1)});
            const auto [mc, se, quadrature] = albedo(glass, hit, direction(cosTheta, 0.3), false);
            CHECK(se < 1.5e-3);
            CHECK(std::abs(mc - quadrature) < 4 * se + 2e-3);
            Rng rng(3);
            double flux = 0;
            for (int k = 0; k < 200000; ++k) {
                const float uLobe = rng.uniform();
                const Vec2 u{rng.uniform(), rng.uniform()};
                if (auto s = glass.sample(hit, direction(cosTheta, 0.3), uLobe, u, Transport::Importance)) flux += s->weight.g;
            }
            CHECK(flux / 200000 <= 1.0);
            if (cosTheta > 0) CHECK(flux / 200000 > 0.85);  // from inside, rough total internal reflection loses more
        }
    }
}

TEST_CASE("rough materials: reciprocity, f(wo, wi) / eta_o^2 = f(wi, wo) / eta_i^2", "[microfacet]") {
    const ConductorReflectance gold{Rgb(1), true, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f)};
    const RoughConductor metal(MicrofacetDistribution(Type::GGX, 0.4f), gold);
    const RoughDielectric glass(MicrofacetDistribution(Type::Beckmann, 0.4f), DielectricInterface{1.5f, Rgb(1), Rgb(1)});
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    Rng rng(5);
    int checked = 0;
    for (int k = 0; k < 2000; ++k) {
        const Vec3 a = direction(2 * rng.uniform() - 1, 2 * M_PI * rng.uniform());
        const Vec3 b = direction(2 * rng.uniform() - 1, 2 * M_PI * rng.uniform());
        const float fm = metal.eval(hit, a, b).r, fmBack = metal.eval(hit, b, a).r;
        CHECK(fm == Approx(fmBack).epsilon(1e-4).margin(1e-6));
        // The index on each direction's side: 1 above, 1.5 below.
        const float etaA = a.z > 0 ? 1 : 1.5f, etaB = b.z > 0 ? 1 : 1.5f;
        const float fg = glass.eval(hit, a, b).r, fgBack = glass.eval(hit, b, a).r;
        CHECK(fg / (etaA * etaA) == Approx(fgBack / (etaB * etaB)).epsilon(1e-3).margin(1e-6));
        checked += fg > 0 && a.z * b.z < 0;
    }
    CHECK(checked > 100);  // refraction was exercised
}

TEST_CASE("rough materials: rough lobes keep backward photons, near-specular ones pass the path on", "[microfacet]") {
    const ConductorReflectance mirror{Rgb(1), false, Rgb(0), Rgb(0)};
    CHECK(RoughConductor(MicrofacetDistribution(Type::GGX, 0.3f), mirror).keepsPhoton());
    CHECK_FALSE(RoughConductor(MicrofacetDistribution(Type::GGX, 0.05f), mirror).keepsPhoton());
    CHECK(RoughDielectric(MicrofacetDistribution(Type::Beckmann, kPhotonRoughness), DielectricInterface{1.5f, Rgb(1), Rgb(1)}).keepsPhoton());
    CHECK(RoughDielectric(MicrofacetDistribution(Type::Beckmann, 0.01f), DielectricInterface{1.5f, Rgb(1), Rgb(1)}).kind() ==
          Material::Kind::Glossy);
}

namespace {

/// F_dr = 2 int_0^1 F(mu, eta) mu dmu, by the midpoint rule.
double diffuseFresnel(float eta) {
    double sum = 0;
    const int n = 100000;
    for (int k = 0; k < n; ++k) {
        const double mu = (k + 0.5) / n;
        sum += 2 * fresnelDielectric(float(mu), eta) * mu / n;
    }
    return sum;
}

}  // namespace

TEST_CASE("plastic: Mitsuba's fits of the diffuse Fresnel reflectance agree with its integral", "[microfacet]") {
    for (float eta : {1.2f, 1.49f, 1.8f, 2.5f}) {
        INFO("eta " << eta);
        CHECK(fresnelDiffuseReflectance(eta) == Approx(diffuseFresnel(eta)).epsilon(3e-3));
        CHECK(fresnelDiffuseReflectance(1 / eta) == Approx(diffuseFresnel(1 / eta)).epsilon(6e-3));
    }
}

TEST_CASE("plastic: sample() follows pdf() (its mirror's share outside it), weight f |cos| / pdf, both sides",
          "[microfacet][chi2]") {
    const Vec3 ng = normalize(Vec3(0.1f, 0.1f, 0.95f)), tilted = normalize(ng + Vec3(0.1f, -0.15f, 0));
    const SmoothPlastic red({1.49f, Rgb(0.7f, 0.4f, 0.2f), Rgb(1), false});
    const SmoothPlastic dark({1.7f, Rgb(0.1f), Rgb(0.8f), true});
    checkSampling(red, hitWith(ng, ng), normalize(Vec3(0.6f, 0.2f, 0.5f)), Transport::Radiance, 51, true);
    checkSampling(red, hitWith(ng, tilted), normalize(Vec3(0.9f, 0.1f, 0.2f)), Transport::Radiance, 52, true);  // grazing: mostly mirror
    checkSampling(dark, hitWith(ng, tilted), normalize(Vec3(-0.2f, 0.3f, -0.8f)), Transport::Radiance, 53, true);
}

TEST_CASE("plastic: its mirror reflects F specular, drawn with Mitsuba's probability", "[microfacet]") {
    const float eta = 1.49f, cosO = 0.6f;
    const SmoothPlastic plastic({eta, Rgb(0.3f, 0.5f, 0.7f), Rgb(0.9f), false});
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    const Vec3 wo = direction(cosO, 0.4);
    const float F = fresnelDielectric(cosO, eta), s = 0.9f / (0.9f + 0.5f);  // the means' share
    const float p = F * s / (F * s + (1 - F) * (1 - s));
    auto mirror = plastic.sample(hit, wo, 0.5f * p, {0.3f, 0.3f}, Transport::Radiance);
    REQUIRE(mirror);
    CHECK(mirror->specular);
    CHECK(length(mirror->wi - reflect(wo, hit.ns)) < 1e-6f);
    CHECK(mirror->pdf == Approx(p).epsilon(1e-5));
    CHECK(mirror->weight.g == Approx(0.9f * F / p).epsilon(1e-5));
    auto base = plastic.sample(hit, wo, p + 0.5f * (1 - p), {0.3f, 0.3f}, Transport::Radiance);
    REQUIRE(base);
    CHECK_FALSE(base->specular);
    CHECK(base->pdf == Approx((1 - p) * base->wi.z / M_PI).epsilon(1e-5));
    // Mitsuba's base: rho / (1 - F_dr(1 / eta)) (1 - F_i)(1 - F_o) / (pi eta^2)
    const float Fi = fresnelDielectric(base->wi.z, eta);
    CHECK(plastic.eval(hit, wo, base->wi).b ==
          Approx(0.7f / (1 - fresnelDiffuseReflectance(1 / eta)) * (1 - F) * (1 - Fi) / (M_PI * eta * eta)).epsilon(1e-5));
    CHECK(plastic.keepsPhoton());
    CHECK(plastic.passesPaths());
    // Mitsuba 3.9.1's plastic of these colours, int_ior 1.49 and ext_ior 1, from
    // the same wo: f cos and pdf towards (0.3, 0.2, 0.93274), and its F_dr(eta), F_dr(1 / eta).
    const SmoothPlastic mitsuba({eta, Rgb(0.3f, 0.5f, 0.7f), Rgb(1), false});
    const Vec3 wi(0.3f, 0.2f, std::sqrt(0.87f));
    const Rgb fCos = mitsuba.eval(hit, wo, wi) * wi.z;
    CHECK(fCos.r == Approx(0.0882643).epsilon(1e-5));
    CHECK(fCos.g == Approx(0.147107).epsilon(1e-5));
    CHECK(fCos.b == Approx(0.20595).epsilon(1e-5));
    CHECK(mitsuba.pdf(hit, wo, wi) == Approx(0.2617030).epsilon(1e-5));
    CHECK(fresnelDiffuseReflectance(eta) == Approx(0.09029997).epsilon(1e-6));
    CHECK(fresnelDiffuseReflectance(1 / eta) == Approx(0.5907325).epsilon(1e-6));
}

TEST_CASE("plastic: white furnace: a white plastic keeps all the light, its mirror and its base together",
          "[microfacet][furnace]") {
    // With diffuse 1 the base's light is (1 - F_i) (1 - F_dr,ext) / (eta^2 (1 - F_dr,int)),
    // and 1 - F_dr(eta) = eta^2 (1 - F_dr(1 / eta)): all of 1 - F_i comes out.
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    for (float eta : {1.33f, 1.49f, 1.9f})
        for (double cosTheta : {0.9, 0.5, 0.15}) {
            INFO("eta " << eta << ", cos theta_o " << cosTheta);
            const SmoothPlastic white({eta, Rgb(1), Rgb(1), false});
            const Vec3 wo = direction(cosTheta, 0.3);
            const auto [mc, se, quadrature] = albedo(white, hit, wo, false);
            const double mirror = fresnelDielectric(float(cosTheta), eta);
            CHECK(se < 1.5e-3);
            CHECK(std::abs(mc - (quadrature + mirror)) < 4 * se + 2e-4);
            CHECK(std::abs(mc - 1) < 4 * se + 6e-3);  // the fits' accuracy
        }
}

TEST_CASE("mask: sample() follows pdf() (the holes' share outside it), weight f |cos| / pdf, where the opacity varies",
          "[microfacet][chi2]") {
    const Vec3 ng = normalize(Vec3(-0.1f, 0.1f, 0.95f));
    const ConductorReflectance gold{Rgb(0.9f), true, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f)};
    const Mask mask(std::make_unique<RoughConductor>(MicrofacetDistribution(Type::GGX, 0.4f), gold),
                    RgbTexture(std::make_shared<HalfAndHalf>()));
    SurfaceHit left = hitWith(ng, ng), right = left;
    left.uv = {0.2f, 0.5f};
    right.uv = {0.7f, 0.5f};
    checkSampling(mask, left, normalize(Vec3(0.4f, 0.2f, 0.6f)), Transport::Radiance, 61, true);
    const Vec3 wo = normalize(Vec3(-0.3f, 0.1f, 0.8f));
    checkSampling(mask, right, wo, Transport::Radiance, 62, true);
    // Through a hole: straight on, weight 1, drawn with 1 - opacity.
    auto hole = mask.sample(right, wo, 0.1f, {0.5f, 0.5f}, Transport::Radiance);
    REQUIRE(hole);
    CHECK(hole->specular);
    CHECK(length(hole->wi + wo) < 1e-6f);
    CHECK(hole->weight.g == Approx(1));
    CHECK(hole->pdf == Approx(0.2f));
    CHECK(mask.keepsPhoton());
    CHECK(mask.passesPaths());  // through its holes
}

TEST_CASE("mixed materials: a backward path's part, drawn with its probability, weighs what it stands for",
          "[microfacet]") {
    // A mask of opacity 0.6 over a plastic: three parts, the hole (1 - o of the
    // whole), the plastic's mirror (o F(cos_o) times a mirror) and its base
    // (o (1 - F) times the base); a part's mean weight is that share.
    const Mask mask(std::make_unique<SmoothPlastic>(PlasticLayers{1.49f, Rgb(0.5f), Rgb(1), false}), Rgb(0.6f));
    const auto plastic = static_cast<const MixedMaterial*>(mask.parts()[1])->parts();
    const SurfaceHit hit = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    const Vec3 wo = direction(0.3, 1.0);
    Rng rng(9);
    const int n = 400000;
    double hole = 0, mirror = 0, base = 0;
    for (int k = 0; k < n; ++k) {
        const Material::Part part = mask.choosePart(hit, wo, rng.uniform());
        REQUIRE(part.material->kind() != Material::Kind::Mixed);
        (part.material == mask.parts()[0] ? hole : part.material == plastic[0] ? mirror : base) += part.weight;
        if (part.material == plastic[1]) CHECK(part.material->keepsPhoton());
    }
    const double F = fresnelDielectric(wo.z, 1.49f);
    // standard errors 0.0008, 0.0004 (the mirror, F = 0.21, drawn 1 time in 5 with weight 0.6) and 0.0009
    CHECK(hole / n == Approx(0.4).margin(0.004));
    CHECK(mirror / n == Approx(0.6 * F).margin(0.002));
    CHECK(base / n == Approx(0.6 * (1 - F)).margin(0.004));
}

TEST_CASE("anisotropic roughness: the lobe stretches along the surface's u, sampled by its pdf", "[microfacet][chi2]") {
    // A hit whose u direction is a tilted tangent: the frame's x follows it.
    const Vec3 ng = normalize(Vec3(0.1f, -0.2f, 0.95f));
    SurfaceHit hit = hitWith(ng, normalize(ng + Vec3(0.1f, 0.05f, 0)));
    hit.dpdu = Vec3(1, 0.3f, 0.2f);
    const Frame frame = hit.tangentFrame(hit.ns);
    CHECK(std::abs(dot(frame.s, hit.ns)) < 1e-6f);
    CHECK(dot(frame.s, normalize(hit.dpdu)) > 0.9f);
    const ConductorReflectance mirror{Rgb(1), false, Rgb(0), Rgb(0)};
    const RoughConductor brushed(MicrofacetDistribution(Type::GGX, 0.08f, 0.5f), mirror);
    checkSampling(brushed, hit, normalize(Vec3(0.3f, 0.2f, 0.8f)), Transport::Radiance, 71);
    const RoughDielectric frosted(MicrofacetDistribution(Type::Beckmann, 0.6f, 0.2f), DielectricInterface{1.5f, Rgb(1), Rgb(1)});
    checkSampling(frosted, hit, normalize(Vec3(-0.2f, 0.4f, 0.7f)), Transport::Radiance, 72);
    // Light off a mirror-like normal spreads along v (alpha 0.5), not along u (0.08):
    // f at a direction turned from the reflection about u (in the ns-v plane) far exceeds f turned about v.
    const Vec3 wo = frame.toWorld(direction(0.8, 0.0)), r = reflect(wo, hit.ns);
    const Vec3 alongV = normalize(r + frame.t * 0.5f), alongU = normalize(r + frame.s * 0.5f);
    CHECK(brushed.eval(hit, wo, alongV).g > 20 * brushed.eval(hit, wo, alongU).g);
    CHECK_FALSE(brushed.keepsPhoton());  // smooth along u: it passes the path on
    CHECK(RoughConductor(MicrofacetDistribution(Type::GGX, 0.4f, 0.3f), mirror).keepsPhoton());
}

TEST_CASE("blendbsdf of a smooth BSDF: its mirror's share outside the density, weights f |cos| / pdf, albedo the blend's",
          "[microfacet][chi2][furnace]") {
    // A mirror blended with a textured weight into a rough gold: two parts.
    const ConductorReflectance gold{Rgb(0.9f), true, Rgb(0.143f, 0.374f, 1.442f), Rgb(3.983f, 2.385f, 1.603f)};
    const DeltaBlend blend(std::make_unique<Conductor>(Rgb(1)), std::make_unique<RoughConductor>(MicrofacetDistribution(Type::GGX, 0.35f), gold),
                           RgbTexture(std::make_shared<HalfAndHalf>()), true);
    const Vec3 ng = normalize(Vec3(0.1f, 0.1f, 0.95f));
    SurfaceHit left = hitWith(ng, ng), right = left;
    left.uv = {0.2f, 0.5f};
    right.uv = {0.7f, 0.5f};
    checkSampling(blend, left, normalize(Vec3(0.4f, 0.2f, 0.6f)), Transport::Radiance, 81, true);
    checkSampling(blend, right, normalize(Vec3(-0.3f, 0.1f, 0.8f)), Transport::Radiance, 82, true);
    // the mirror's weight 0.8 where the texture is bright: albedo 0.8 + 0.2 of the gold's
    const SurfaceHit flat = [&] {
        SurfaceHit h = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
        h.uv = right.uv;
        return h;
    }();
    const Vec3 wo = direction(0.6, 0.2);
    const auto [mcGold, seGold, quadGold] = albedo(RoughConductor(MicrofacetDistribution(Type::GGX, 0.35f), gold), flat, wo, false);
    const auto [mc, se, quadrature] = albedo(blend, flat, wo, false);
    CHECK(se < 1.5e-3);
    CHECK(std::abs(mc - (0.8 + 0.2 * quadGold)) < 4 * se + 1e-3);
    CHECK(std::abs(quadrature - 0.2 * quadGold) < 2e-3);  // f holds the gold's lobe only
}

namespace {

/// A flat hit facing +z whose u runs along +x (Mitsuba's rectangle).
SurfaceHit flatHit() {
    SurfaceHit h = hitWith(Vec3(0, 0, 1), Vec3(0, 0, 1));
    h.dpdu = Vec3(2, 0, 0);
    return h;
}

/// A constant normal map's colour for the normal n of the surface's frame.
Rgb storedNormal(Vec3 n) { return Rgb((n.x + 1) / 2, (n.y + 1) / 2, (n.z + 1) / 2); }

NormalMap::Options normalMapOptions(bool mirroredBack, bool flip, bool terminator) {
    NormalMap::Options o;
    o.mirroredBack = mirroredBack;
    o.flipInvalidNormals = flip;
    o.shadowTerminator = terminator;
    return o;
}

}  // namespace

TEST_CASE("normal maps: f |cos| is Mitsuba's, its normal mirrored where the view is behind it, shadowed or not",
          "[microfacet]") {
    // Mitsuba 3.9.1's normalmap (rgb 0.725, 0.4, 0.935) over a white one-sided diffuse on
    // its rectangle: eval(view, light), which holds the cosine.
    struct Case {
        Vec3 view, light;
        float shadowed, plain;
    };
    const Case cases[] = {
        {{0.200916f, 0.100458f, 0.974444f}, {-0.505076f, 0.303046f, 0.808122f}, 0.131497f, 0.132193f},
        {{-0.947368f, 0.052632f, 0.315789f}, {0.309426f, -0.206284f, 0.928279f}, 0.199354f, 0.199673f},  // mirrored
        {{0.105409f, 0.843274f, 0.527046f}, {0.952579f, 0.136083f, 0.272166f}, 0.182666f, 0.203215f},
        {{-0.978550f, 0, 0.206010f}, {0.717137f, 0.597614f, 0.358569f}, 0.032555f, 0.034632f},  // mirrored
    };
    const Rgb stored(0.725f, 0.4f, 0.935f);
    const SurfaceHit hit = flatHit();
    for (bool terminator : {true, false}) {
        const NormalMap bumpy(std::make_unique<Diffuse>(Rgb(1), true), stored, normalMapOptions(false, true, terminator));
        CHECK(bumpy.kind() == Material::Kind::Glossy);  // f changes with wi
        CHECK(bumpy.keepsPhoton());
        for (const Case& c : cases) {
            INFO("view " << c.view.x << " " << c.view.y << " " << c.view.z << ", terminator " << terminator);
            const float f = bumpy.eval(hit, c.view, c.light).g * std::abs(c.light.z);
            CHECK(f == Approx(terminator ? c.shadowed : c.plain).epsilon(2e-5));
        }
    }
}

TEST_CASE("normal maps: sample() follows pdf() in the bent frame, weight f |cos| / pdf, from either side, either transport",
          "[microfacet][chi2]") {
    const SurfaceHit hit = flatHit();
    const Rgb tilted = storedNormal(normalize(Vec3(0.5f, -0.3f, 0.8f)));
    const NormalMap diffuse(std::make_unique<Diffuse>(Rgb(0.8f), false), tilted, normalMapOptions(false, true, true));
    checkSampling(diffuse, hit, normalize(Vec3(0.3f, 0.2f, 0.9f)), Transport::Radiance, 61);
    checkSampling(diffuse, hit, normalize(Vec3(-0.9f, 0.3f, 0.25f)), Transport::Radiance, 62);  // mirrored to the view
    const ConductorReflectance copper{Rgb(1), true, Rgb(0.27f, 0.68f, 1.3f), Rgb(3.6f, 2.6f, 2.3f)};
    const NormalMap metal(std::make_unique<RoughConductor>(MicrofacetDistribution(Type::GGX, 0.3f), copper), tilted,
                          normalMapOptions(true, true, true));
    checkSampling(metal, hit, normalize(Vec3(0.2f, -0.4f, 0.7f)), Transport::Radiance, 63);
    checkSampling(metal, hit, normalize(Vec3(0.2f, -0.4f, -0.7f)), Transport::Radiance, 64);  // the mirrored back
    // a forward ray's view, drawn in either frame (importancePdf)
    checkSampling(diffuse, hit, normalize(Vec3(-0.6f, 0.3f, 0.5f)), Transport::Importance, 65);
    checkSampling(metal, hit, normalize(Vec3(0.5f, 0.1f, -0.6f)), Transport::Importance, 66);
}

TEST_CASE("normal maps: a forward ray's view, drawn in either frame, weighs f(view, light) |cos| / pdf on average",
          "[microfacet]") {
    // Importance transport knows the light's side only: the mean weight over the
    // views it draws is the integral of f(v, wi) |v . ns| over v, f with the view
    // on the camera's side as eval has it, for a light from which some views
    // see the normal mirrored and some do not.
    const SurfaceHit hit = flatHit();
    const Rgb tilted = storedNormal(normalize(Vec3(0.6f, 0.2f, 0.75f)));
    for (bool mirroredBack : {false, true}) {
        const NormalMap bumpy(std::make_unique<Diffuse>(Rgb(0.9f), false), tilted, normalMapOptions(mirroredBack, true, true));
        for (Vec3 wi : {normalize(Vec3(0.2f, 0.1f, 0.9f)), normalize(Vec3(-0.7f, 0.2f, 0.4f)), normalize(Vec3(0.5f, 0.3f, -0.6f))}) {
            INFO("light " << wi.x << " " << wi.y << " " << wi.z << ", mirrored back " << mirroredBack);
            Rng rng(71);
            const int n = 1000000;
            double sum = 0, sum2 = 0;
            size_t badWeight = 0;
            for (int k = 0; k < n; ++k) {
                const float uLobe = rng.uniform();
                const Vec2 u{rng.uniform(), rng.uniform()};
                auto s = bumpy.sample(hit, wi, uLobe, u, Transport::Importance);
                if (!s) continue;
                const double expect = double(bumpy.eval(hit, s->wi, wi).g) * std::abs(s->wi.z) / s->pdf;
                if (!(std::abs(expect - s->weight.g) <= 2e-3 * std::max(expect, 1e-3))) ++badWeight;
                sum += s->weight.g;
                sum2 += double(s->weight.g) * s->weight.g;
            }
            const double mean = sum / n, standardError = std::sqrt((sum2 / n - mean * mean) / n);
            const double exact = integrate([&](Vec3 v) { return double(bumpy.eval(hit, v, wi).g) * std::abs(v.z); });
            CHECK(badWeight == 0);
            CHECK(exact > 0.1);
            CHECK(standardError < 0.003 * exact);  // sees a 1.2 % error at 4 standard errors
            CHECK(std::abs(mean - exact) < 4 * standardError + 1e-4);
        }
    }
}

TEST_CASE("bump maps: f |cos| is Mitsuba's, the height's slopes bending the frame along dp/du and dp/dv", "[microfacet]") {
    // Mitsuba 3.9.1's bumpmap (scale 0.04) of tests/scenes/textures/grey.png (raw, to_uv
    // scaled by (2, 1.5)) over a white one-sided diffuse, on a rectangle turned by 30
    // degrees and stretched by 1.5 along x: its uv, dp/du, dp/dv and eval at three hits.
    struct Case {
        Vec2 uv;
        Vec3 dpdu, dpdv, ns, view, light;
        float f;
    };
    const Case cases[] = {
        {{0.562201f, 0.561602f}, {2.598076f, 1.5f, 0}, {-1, 1.732051f, 0}, {0, 0, 1}, {0.200916f, 0.100458f, 0.974444f},
         {-0.505076f, 0.303046f, 0.808122f}, 0.272041f},
        {{0.385128f, 0.801554f}, {2.598076f, 1.5f, 0}, {-1, 1.732051f, 0}, {0, 0, 1}, {-0.358569f, 0.597614f, 0.717137f},
         {0.398015f, -0.199007f, 0.895533f}, 0.299880f},
        {{0.618739f, 0.108494f}, {2.598076f, 1.5f, 0}, {-1, 1.732051f, 0}, {0, 0, 1}, {0.884652f, 0.147442f, 0.442326f},
         {-0.226455f, 0.792594f, 0.566139f}, 0.160963f},
    };
    const SceneNode root = SceneNode::parse("height: {type: bitmap, filename: grey.png, raw: true, to_uv: [{scale: [2, 1.5, 1]}]}\n",
                                            std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/textures/probe.yaml");
    const RgbTexture height = readRgbTexture(root.optionalChild("height"), Rgb(0), {0, 1});
    const BumpMap bumpy(std::make_unique<Diffuse>(Rgb(1), true), height, 0.04f, normalMapOptions(false, true, true));
    for (const Case& c : cases) {
        INFO("uv " << c.uv.x << " " << c.uv.y);
        SurfaceHit hit = hitWith(c.ns, c.ns);
        hit.uv = c.uv;
        hit.dpdu = c.dpdu;
        hit.dpdv = c.dpdv;
        const float f = bumpy.eval(hit, c.view, c.light).g * std::abs(dot(c.light, hit.ns));
        CHECK(f == Approx(c.f).epsilon(2e-5));
        CHECK(std::abs(f - std::abs(c.light.z) / float(M_PI)) > 0.005f);  // the bend shows
    }
}

namespace {

/// A principled material of Mitsuba's parameters (given as JSON: numbers, or lists for colours).
std::unique_ptr<Material> principledOf(const nlohmann::json& parameters, bool oneSided = false) {
    std::string yaml = "m: {type: principled";
    for (const auto& [key, value] : parameters.items()) yaml += ", " + key + ": " + value.dump();
    yaml += std::string(", one_sided: ") + (oneSided ? "true" : "false") + "}\n";
    return createMaterial(SceneNode::parse(yaml, "/tmp/principled.yaml").child("m"));
}

}  // namespace

TEST_CASE("principled: f |cos| and the pdf are Mitsuba's, lobe by lobe", "[microfacet]") {
    // bench/references/probe_principled.py: Mitsuba 3.9.1's principled at random
    // views above the surface and lights anywhere, for parameter sets that turn on
    // each lobe (sheen, clearcoat, metallic, tints, anisotropy, flatness, rates)
    const nlohmann::json probe = nlohmann::json::parse(
        test::readText(std::string(SPBPM_SOURCE_DIR) + "/tests/references/mitsuba/principled-probe.json"));
    const SurfaceHit hit = flatHit();
    for (const auto& set : probe.at("probes")) {
        INFO(set.at("parameters").dump());
        const auto material = principledOf(set["parameters"], true);
        double worstF = 0, worstAdjoint = 0, worstPdf = 0;
        auto difference = [](Rgb ours, const nlohmann::json& theirs) {
            const float o[3] = {ours.r, ours.g, ours.b};
            double worst = 0;
            for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(o[c] - double(theirs[c])) / std::max(double(theirs[c]), 1e-3));
            return worst;
        };
        for (const auto& pair : set.at("pairs")) {
            const Vec3 view(pair["view"][0], pair["view"][1], pair["view"][2]), light(pair["light"][0], pair["light"][1], pair["light"][2]);
            worstF = std::max(worstF, difference(material->eval(hit, view, light) * std::abs(light.z), pair["eval"]));
            // importance transport's f(light side, next) is radiance's with the two swapped
            worstAdjoint = std::max(worstAdjoint, difference(material->eval(hit, light, view) * std::abs(light.z), pair["eval_importance"]));
            const double pdf = pair["pdf"];
            worstPdf = std::max(worstPdf, std::abs(material->pdf(hit, view, light) - pdf) / std::max(pdf, 1e-3));
        }
        INFO("worst relative differences: f " << worstF << ", importance's f " << worstAdjoint << ", pdf " << worstPdf);
        CHECK(worstF < 1e-4);
        CHECK(worstAdjoint < 1e-4);
        CHECK(worstPdf < 1e-4);
    }
}

TEST_CASE("principled: sample() follows pdf(), weight f |cos| / pdf, for every lobe, both sides and transports",
          "[microfacet][chi2]") {
    const SurfaceHit hit = flatHit();
    const nlohmann::json everything = {{"base_color", {0.8, 0.3, 0.2}}, {"roughness", 0.3}, {"metallic", 0.4}, {"sheen", 0.7},
                                       {"clearcoat", 0.8},           {"clearcoat_gloss", 0.3}, {"anisotropic", 0.5}};
    const auto twoSided = principledOf(everything);
    checkSampling(*twoSided, hit, normalize(Vec3(0.3f, 0.2f, 0.9f)), Transport::Radiance, 81);
    checkSampling(*twoSided, hit, normalize(Vec3(-0.8f, 0.1f, 0.3f)), Transport::Radiance, 82);
    checkSampling(*twoSided, hit, normalize(Vec3(0.4f, -0.3f, -0.6f)), Transport::Importance, 83);
    const auto metal = principledOf({{"base_color", {0.9, 0.6, 0.3}}, {"roughness", 0.6}, {"metallic", 1.0}}, true);
    checkSampling(*metal, hit, normalize(Vec3(0.5f, 0.5f, 0.7f)), Transport::Radiance, 84);
    const auto rates = principledOf({{"clearcoat", 1.0}, {"clearcoat_sampling_rate", 4.0}, {"diffuse_reflectance_sampling_rate", 0.2}}, true);
    checkSampling(*rates, hit, normalize(Vec3(0.1f, 0.6f, 0.6f)), Transport::Radiance, 85);
    // transmitting: reflection and refraction from either side, for radiance and flux
    const auto glassy = principledOf({{"base_color", {0.9, 0.8, 0.6}}, {"spec_trans", 0.7}, {"roughness", 0.5}, {"eta", 1.5},
                                      {"clearcoat", 0.5}, {"sheen", 0.4}}, true);
    for (auto [wo, seed] : {std::pair{normalize(Vec3(0.3f, 0.2f, 0.9f)), 86}, {normalize(Vec3(-0.5f, 0.4f, -0.6f)), 87}}) {
        checkSampling(*glassy, hit, wo, Transport::Radiance, uint64_t(seed));
        checkSampling(*glassy, hit, wo, Transport::Importance, uint64_t(seed) + 10);
        // a forward ray's weight is f with the directions swapped (the adjoint): |cos_i| / pdf
        Rng rng{uint64_t(seed)};
        int badAdjoint = 0, refracted = 0;
        for (int k = 0; k < 20000; ++k) {
            const float uLobe = rng.uniform();
            const Vec2 u{rng.uniform(), rng.uniform()};
            const auto s = glassy->sample(hit, wo, uLobe, u, Transport::Importance);
            if (!s) continue;
            refracted += s->wi.z * wo.z < 0;
            const Rgb expect = glassy->eval(hit, s->wi, wo) * (std::abs(s->wi.z) / s->pdf);
            badAdjoint += !(std::abs(expect.g - s->weight.g) <= 2e-3f * std::max(expect.g, 1e-3f));
        }
        CHECK(badAdjoint == 0);
        CHECK(refracted > 1000);
    }
    CHECK(!metal->sample(hit, Vec3(0, 0.6f, -0.8f), 0.5f, {0.3f, 0.4f}, Transport::Radiance));  // one-sided: black from the back
    CHECK(metal->eval(hit, Vec3(0, 0.6f, -0.8f), Vec3(0, -0.6f, -0.8f)).g == 0);
}

TEST_CASE("principled: white furnace: a white principled keeps at most all the light", "[microfacet][furnace]") {
    const SurfaceHit hit = flatHit();
    // its diffuse lobe alone (Burley's retro-reflection adds light at grazing views
    // with rough surfaces: Mitsuba's keeps it), and the whole material
    const auto white = principledOf({{"base_color", 1.0}, {"roughness", 0.2}, {"specular", 0.0}});
    for (Vec3 wo : {normalize(Vec3(0.1f, 0, 1)), normalize(Vec3(1, 0, 1)), normalize(Vec3(1, 0.2f, 0.25f))}) {
        const Albedo a = albedo(*white, hit, wo, false);
        INFO("cos " << wo.z << ": " << a.mc << " +- " << a.standardError << ", quadrature " << a.quadrature);
        CHECK(std::abs(a.mc - a.quadrature) < 4 * a.standardError + 2e-3);
        CHECK(a.standardError < 2e-3);
        CHECK(a.mc < 1.0 + 4 * a.standardError);
    }
}

TEST_CASE("principled: what it cannot be is refused, naming the key", "[microfacet]") {
    auto errorOf = [](const std::string& keys) {
        try {
            createMaterial(SceneNode::parse("m: {type: principled, " + keys + "}\n", "/tmp/p.yaml").child("m"));
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(errorOf("spec_trans: 0.5, one_sided: false"), Catch::Matchers::Contains("one_sided: a principled that transmits"));
    CHECK_THAT(errorOf("eta: 1.5, specular: 0.5"), Catch::Matchers::Contains("eta: give eta or specular, not both"));
    CHECK_THAT(errorOf("metallic: 1.5"), Catch::Matchers::Contains("metallic"));
}

TEST_CASE("conductors: eta and k may be textures, the Fresnel of the indices at each hit", "[microfacet]") {
    auto conductor = [](const std::string& keys) {
        return createMaterial(SceneNode::parse("m: {type: conductor, " + keys + "}\n", "/tmp/conductor.yaml").child("m"));
    };
    const auto textured = conductor("eta: {type: checkerboard, color0: [0.2, 0.9, 1.3], color1: [1.5, 0.4, 0.3]}, k: 2.5");
    const auto first = conductor("eta: [0.2, 0.9, 1.3], k: 2.5"), second = conductor("eta: [1.5, 0.4, 0.3], k: 2.5");
    const Vec3 wo = normalize(Vec3(0.4f, 0.1f, 0.8f));
    auto weight = [&](const Material& m, Vec2 uv) {
        SurfaceHit hit = flatHit();
        hit.uv = uv;
        return m.sample(hit, wo, 0.5f, {0.5f, 0.5f}, Transport::Radiance)->weight;
    };
    // the checkerboard's two squares, one of each colour
    const Rgb a = weight(*textured, {0.25f, 0.25f}), b = weight(*textured, {0.75f, 0.25f});
    const Rgb one = weight(*first, {0.25f, 0.25f}), two = weight(*second, {0.25f, 0.25f});
    auto same = [](Rgb x, Rgb y) { return x.r == Approx(y.r) && x.g == Approx(y.g) && x.b == Approx(y.b); };
    CHECK(((same(a, one) && same(b, two)) || (same(a, two) && same(b, one))));
    CHECK(!same(one, two));
}

TEST_CASE("principled: one that transmits with eta 1 or specular 0 (Mitsuba makes it 1.001) lets the light through, finitely", "[microfacet]") {
    const SurfaceHit hit = flatHit();
    for (const char* index : {"eta: 1", "specular: 0"}) {
        INFO(index);
        const auto clear = createMaterial(
            SceneNode::parse(std::string("m: {type: principled, base_color: 1, spec_trans: 1, roughness: 0.3, ") + index + "}\n", "/tmp/p.yaml").child("m"));
        Rng rng(9);
        int drawn = 0, refracted = 0, finite = 0;
        for (int k = 0; k < 20000; ++k) {
            const float uLobe = rng.uniform();
            const Vec2 u{rng.uniform(), rng.uniform()};
            const auto s = clear->sample(hit, normalize(Vec3(0.2f, 0.1f, 0.9f)), uLobe, u, Transport::Radiance);
            if (!s) continue;
            ++drawn;
            refracted += s->wi.z < 0;
            finite += std::isfinite(s->weight.g) && std::isfinite(s->pdf);
            if (s->wi.z < 0) CHECK(s->weight.g == Approx(1).margin(0.2));  // nearly no bend, nearly all through
        }
        CHECK(refracted > 15000);
        CHECK(finite == drawn);
    }
}
