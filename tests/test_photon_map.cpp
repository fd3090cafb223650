// The backward photon map on its own: which forward-ray hits deposit into which
// backward photons, and the progressive radius sequence.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include "core/random.h"
#include "integrators/spbpm/surface_photon_map.h"
#include "integrators/spbpm/radius_schedule.h"
#include "materials/rough_conductor.h"
#include "materials/rough_plastic.h"
#include "textures/texture.h"

using namespace spbpm;

namespace {

BackwardPhoton photonAt(Vec3 p, Vec3 n, float radius, uint16_t segments = 1) {
    BackwardPhoton ph;
    ph.p = p;
    ph.ng = ph.ns = n;
    ph.beta = Rgb(1);
    ph.f = Rgb(1);
    ph.radius2 = radius * radius;
    ph.segments = segments;
    return ph;
}

ForwardHit hitAt(Vec3 p, Vec3 n, int segments = 2) { return ForwardHit{p, n, n, Rgb(1), segments}; }

}  // namespace

TEST_CASE("photon map: a hit deposits into exactly the photons within their radius", "[photonmap]") {
    // a random cloud of photons on the plane z = 0 with random radii, and random hits
    Rng rng(7, 1);
    std::vector<BackwardPhoton> photons;
    for (int i = 0; i < 2000; ++i)
        photons.push_back(photonAt({rng.uniform(), rng.uniform(), 0}, {0, 0, 1}, 0.01f + 0.05f * rng.uniform()));
    SurfacePhotonMap map;
    map.build(photons);
    std::vector<ForwardHit> hits;
    for (int j = 0; j < 3000; ++j) hits.push_back(hitAt({1.2f * rng.uniform() - 0.1f, 1.2f * rng.uniform() - 0.1f, 0}, {0, 0, 1}));
    RayCounts counts;
    map.deposit(hits, 64, counts);
    uint64_t expectedDeposits = 0;
    for (size_t i = 0; i < photons.size(); ++i) {
        int inside = 0;
        for (const ForwardHit& h : hits) inside += lengthSquared(h.p - photons[i].p) < photons[i].radius2;
        expectedDeposits += uint64_t(inside);
        REQUIRE(map.flux(i, LightComponent::Indirect).r == Approx(double(inside)));
    }
    CHECK(counts.deposits == expectedDeposits);
}

TEST_CASE("photon map: the far side, a parallel surface nearby and long paths do not deposit", "[photonmap]") {
    SurfacePhotonMap map;
    map.build({photonAt({0, 0, 0}, {0, 0, 1}, 0.1f, 3)});
    RayCounts counts;
    std::vector<ForwardHit> hits = {
        hitAt({0.01f, 0, 0}, {0, 0, -1}),     // the other side of the surface
        hitAt({0.01f, 0, 0.05f}, {0, 0, 1}),  // a parallel surface 0.5 r in front
        hitAt({0.01f, 0, 0}, {1, 0, 0}),      // a perpendicular surface (a corner)
        hitAt({0.01f, 0, 0}, {0, 0, 1}, 62),  // 3 + 62 segments > max depth 64
        hitAt({0.01f, 0, 0.005f}, {0, 0, 1}), // within the slab: deposits
    };
    map.deposit(hits, 64, counts);
    CHECK(counts.deposits == 1);
    CHECK(map.flux(0, LightComponent::Indirect).r == Approx(1.0));
}

TEST_CASE("photon map: each light component's flux is summed apart", "[photonmap]") {
    SurfacePhotonMap map;
    map.build({photonAt({0, 0, 0}, {0, 0, 1}, 0.1f, 3)});
    RayCounts counts;
    std::vector<ForwardHit> hits(3, hitAt({0.01f, 0, 0}, {0, 0, 1}));
    hits[0].flux = Rgb(1);
    hits[1].flux = Rgb(2), hits[1].component = LightComponent::Caustics;
    hits[2].flux = Rgb(4), hits[2].component = LightComponent::Volume;
    map.deposit(hits, 64, counts);
    CHECK(map.flux(0, LightComponent::Indirect).r == Approx(1.0));
    CHECK(map.flux(0, LightComponent::Caustics).g == Approx(2.0));
    CHECK(map.flux(0, LightComponent::Volume).b == Approx(4.0));
    CHECK(counts.deposits == 3);
    CHECK(counts.causticDeposits == 1);
}

TEST_CASE("photon map: a photon's flux keeps every small deposit after a large one", "[photonmap][hard]") {
    // The precision of long renders: a float sum stops growing once it is 2^24
    // times the deposits added to it (2^24 + 1 rounds to 2^24), so a photon
    // that met one bright forward ray would lose the million dim ones after
    // it. The sums are double: exact here, and within 1e10 * 2^-53 ~ 1e-6
    // relative after the 1e10 deposits of a very long iteration.
    SurfacePhotonMap map;
    map.build({photonAt({0, 0, 0}, {0, 0, 1}, 0.1f)});
    RayCounts counts;
    std::vector<ForwardHit> bright(1, hitAt({0.01f, 0, 0}, {0, 0, 1}));
    bright[0].flux = Rgb(float(1 << 24));
    map.deposit(bright, 64, counts);
    const std::vector<ForwardHit> dim(1 << 20, hitAt({0.01f, 0, 0}, {0, 0, 1}));
    map.deposit(dim, 64, counts);
    CHECK(counts.deposits == (1u << 20) + 1);
    CHECK(map.flux(0, LightComponent::Indirect).r == float((1 << 24) + (1 << 20)));  // exact in float too
}

TEST_CASE("photon map: a non-finite flux is counted and kept out", "[photonmap]") {
    SurfacePhotonMap map;
    map.build({photonAt({0, 0, 0}, {0, 0, 1}, 0.1f)});
    RayCounts counts;
    std::vector<ForwardHit> hits = {ForwardHit{{0, 0, 0}, {0, 0, 1}, {0, 0, 1}, Rgb(NAN), 2}};
    map.deposit(hits, 64, counts);
    CHECK(counts.rejectedSamples == 1);
    CHECK(map.flux(0, LightComponent::Indirect).r == 0.0);
}

namespace {

/// Two glossy photons at x = 0 and x = 5 on the plane z = 0, and a forward ray
/// from wi landing on each: the flux each takes, checked to be f(wo, wi) of its
/// own surface point (its uv and u direction).
std::array<double, 2> glossyDeposits(const std::array<GlossyPhoton, 2>& glossy, Vec3 wi) {
    const Vec3 n{0, 0, 1};
    std::vector<BackwardPhoton> photons;
    std::vector<ForwardHit> hits;
    for (size_t i = 0; i < 2; ++i) {
        BackwardPhoton ph = photonAt({5.0f * float(i), 0, 0}, n, 0.1f);
        ph.glossy = glossy[i];
        photons.push_back(ph);
        hits.push_back(ForwardHit{{5.0f * float(i), 0, 0}, n, wi, Rgb(1), 2});
    }
    SurfacePhotonMap map;
    map.build(photons);
    RayCounts counts;
    map.deposit(hits, 64, counts);
    REQUIRE(counts.deposits == 2);
    std::array<double, 2> flux{};
    for (size_t i = 0; i < 2; ++i) {
        SurfaceHit at;
        at.ng = at.ns = n;
        at.uv = glossy[i].uv;
        at.dpdu = glossy[i].dpdu;
        flux[i] = map.flux(i, LightComponent::Indirect).g;
        CHECK(flux[i] == Approx(glossy[i].material->eval(at, glossy[i].wo, wi).g).epsilon(1e-5));
    }
    return flux;
}

}  // namespace

TEST_CASE("photon map: a glossy photon's deposit evaluates its BSDF at its own texture coordinates", "[photonmap][textures]") {
    // Two photons of one textured rough plastic, in a light and a dark square of
    // its checkerboard: each deposit is f(wo, wi) at the photon's own uv.
    class Checks final : public Texture {
    public:
        Rgb eval(Vec2 uv) const override { return uv.x < 0.5f ? Rgb(0.9f) : Rgb(0.1f); }
        Rgb mean() const override { return Rgb(0.5f); }
        float minimumLuminance() const override { return 0.1f; }
    };
    const RoughPlastic plastic(MicrofacetDistribution(MicrofacetDistribution::Type::GGX, 0.4f),
                               {1.5f, RgbTexture(std::make_shared<Checks>()), Rgb(1), false});
    const Vec3 wo = normalize(Vec3(0.3f, 0.1f, 0.9f)), wi = normalize(Vec3(-0.5f, 0.2f, 0.7f));
    const auto flux = glossyDeposits({GlossyPhoton{&plastic, wo, false, {0.25f, 0.5f}, {1, 0, 0}},
                                      GlossyPhoton{&plastic, wo, false, {0.75f, 0.5f}, {1, 0, 0}}}, wi);
    CHECK(flux[0] > 2 * flux[1]);
}

TEST_CASE("photon map: an anisotropic glossy photon's deposit evaluates its BSDF along its own u direction",
          "[photonmap]") {
    // Two photons of one brushed metal whose surfaces' u point along x and along y:
    // the same forward ray deposits f of each one's own orientation.
    const ConductorReflectance mirror{Rgb(1), false, Rgb(0), Rgb(0)};
    const RoughConductor brushed(MicrofacetDistribution(MicrofacetDistribution::Type::GGX, 0.3f, 1.2f), mirror);
    const Vec3 wo = normalize(Vec3(0.6f, 0, 0.8f)), wi = normalize(Vec3(-0.3f, 0.5f, 0.8f));
    const auto flux = glossyDeposits({GlossyPhoton{&brushed, wo, false, {}, {1, 0, 0}},
                                      GlossyPhoton{&brushed, wo, false, {}, {0, 1, 0}}}, wi);
    CHECK(std::abs(std::log(flux[0] / flux[1])) > std::log(1.5));  // the orientations differ
}

TEST_CASE("radius schedule: closed form equals the product of probabilistic PPM", "[photonmap]") {
    for (double alpha : {0.5, 2.0 / 3.0, 0.9}) {
        double product = 1;
        for (int i = 1; i <= 5000; ++i) {
            REQUIRE(radiusSquaredFactor(i, alpha) == Approx(product).epsilon(1e-9));
            product *= (i + alpha) / (i + 1);
        }
    }
}
