// spbpm-mis's weights (integrators/common/path_mis.h). On random paths, with
// surface, medium and specular vertices and every light type, the weights that the
// two halves compute incrementally and apart (the backward path's for its emitter
// hit and its light sample, the forward ray's for its merge) are the balance
// heuristic's P_t / (P_U + P_N + P_M), with the densities written out as the
// products that define them, and sum to 1. Each technique alone (no path going
// on, or no forward ray) renders the image of the estimator it leaves.
#include <catch2/catch.hpp>
#include <cmath>
#include <memory>
#include <vector>
#include "core/random.h"
#include "core/warp.h"
#include "geometry/shape.h"
#include "integrators/common/path_mis.h"
#include "lights/area_light.h"
#include "lights/infinite_lights.h"
#include "lights/point_lights.h"
#include "media/phase_function.h"
#include "render_check.h"

using namespace spbpm;

namespace {

/// A vertex of a test path: a Lambertian surface, a collision in a medium with a
/// Henyey-Greenstein phase function, or a specular surface whose lobe has
/// probability `lobe` both ways.
struct Vertex {
    enum class Kind { Surface, Medium, Specular } kind;
    Vec3 p, n;
    float g = 0, lobe = 1;

    /// The density of leaving towards wi having arrived from wo (both away from p).
    double pdf(Vec3 wo, Vec3 wi) const {
        if (kind == Kind::Medium) return PhaseFunction(g).pdf(wo, wi);
        if (kind == Kind::Specular) return lobe;
        return std::abs(dot(n, wi)) * kInvPi;
    }
    double cosine(Vec3 w) const { return kind == Kind::Medium ? 1.0 : std::abs(dot(n, w)); }
};

Vec3 randomUnit(Rng& rng) { return sampleUniformSphere({rng.uniform(), rng.uniform()}); }
Vec3 randomPoint(Rng& rng) { return Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * 2.0f - Vec3(1); }

Vertex randomVertex(Rng& rng, bool specularAllowed) {
    float u = rng.uniform();
    Vertex v{u < 0.45f ? Vertex::Kind::Surface : u < 0.8f || !specularAllowed ? Vertex::Kind::Medium : Vertex::Kind::Specular,
             randomPoint(rng), randomUnit(rng)};
    v.g = 1.8f * rng.uniform() - 0.9f;
    v.lobe = 0.1f + 0.9f * rng.uniform();
    return v;
}

Shape makeSphereLight(Vec3 center, float radius) {
    Shape s;
    s.name = "sphere";
    s.geometry = Sphere{center, radius};
    s.emission = Rgb(1);
    s.prepareSampling();
    return s;
}

/// A light of each type, and whether a backward path can hit it.
struct TestLights {
    Shape sphere = makeSphereLight(Vec3(0, 3, 0), 0.5f);
    std::vector<std::unique_ptr<Light>> lights;
    TestLights() {
        lights.push_back(std::make_unique<AreaLight>(sphere));
        lights.push_back(std::make_unique<PointLight>(Vec3(0.3f, 2, 0.1f), Rgb(1)));
        lights.push_back(std::make_unique<SpotLight>(Vec3(0.3f, 2, 0.1f), Vec3(0, -1, 0), Rgb(1), 89.0f, 30.0f));
        lights.push_back(std::make_unique<DirectionalLight>(Vec3(0.2f, -1, 0.3f), Rgb(1)));
        lights.push_back(std::make_unique<ConstantEnvironment>(Rgb(1)));
        for (auto& l : lights) l->setSceneSphere({Vec3(0), 2});
    }
};

struct Weights {
    double U, N, M;
};

/// The light's end of a path: its point (or, at infinity, the direction towards
/// it from x_{k-1}) and its densities towards x_{k-1}.
struct LightEnd {
    Vec3 p;          // finite lights
    Vec3 toLight;    // unit, from x_{k-1}
    double d2 = 1;   // 1 at infinity
    EmissionDensity density;
    double neePdf = 0;  // light sampling's solid-angle density of toLight, its choice aside
};

LightEnd lightEnd(const Light& light, Vec3 from, Rng& rng) {
    LightEnd end;
    EmissionDensity probe = light.emissionDensity(Vec3(0, 0, 1), Vec3(0, 0, 1));
    if (probe.atInfinity) {
        end.toLight = dynamic_cast<const DirectionalLight*>(&light) ? normalize(Vec3(-0.2f, 1, -0.3f)) : randomUnit(rng);
    } else {
        end.p = dynamic_cast<const AreaLight*>(&light) ? Vec3(0, 3, 0) + randomUnit(rng) * 0.5f : Vec3(0.3f, 2, 0.1f);
        end.toLight = normalize(end.p - from);
        end.d2 = lengthSquared(end.p - from);
    }
    Vec3 n = dynamic_cast<const AreaLight*>(&light) ? normalize(end.p - Vec3(0, 3, 0)) : Vec3(0, 0, 1);
    end.density = light.emissionDensity(n, -end.toLight);
    const bool delta = probe.cosine == 0;
    end.neePdf = delta ? 1 : end.density.atInfinity ? end.density.lightSampling
                                                    : end.density.lightSampling * end.d2 / end.density.cosine;
    return end;
}

/// The three weights written out as products of densities (path_mis.h's
/// definitions). path: x_1 .. x_{k-1}; wo the backward path's direction at x_1.
Weights definedWeights(const std::vector<Vertex>& x, Vec3 wo, const LightEnd& L, float pick, double AN, bool canHit) {
    const size_t last = x.size() - 1;  // x_{k-1}
    auto dir = [&](size_t i, size_t j) { return normalize(x[j].p - x[i].p); };
    auto d2 = [&](size_t i, size_t j) { return double(lengthSquared(x[j].p - x[i].p)); };
    auto into = [&](size_t i) { return i == 0 ? wo : dir(i, i - 1); };  // towards the camera at x_i
    double fwd = 1, rev = AN;
    for (size_t i = 1; i <= last; ++i) {  // x_i sampled from x_{i-1} by the backward path
        fwd *= x[i - 1].pdf(into(i - 1), dir(i - 1, i)) * x[i].cosine(dir(i, i - 1)) / d2(i - 1, i);
    }
    for (size_t i = 0; i < last; ++i) {  // x_i sampled from x_{i+1} by the forward ray
        Vec3 fromNext = i + 1 == last ? L.toLight : dir(i + 1, i + 2);
        const double area = i == 0 && x[0].kind == Vertex::Kind::Medium ? 1.0 : x[i].cosine(dir(i, i + 1));
        rev *= x[i + 1].pdf(fromNext, dir(i + 1, i)) * area / d2(i, i + 1);
    }
    // x_{k-1} from the light, and the light's own density.
    rev *= double(pick) * L.density.position * L.density.direction * x[last].cosine(L.toLight) / L.d2;
    const double U = canHit ? fwd * x[last].pdf(into(last), L.toLight) * L.density.cosine / L.d2 : 0.0;
    const double N = x[last].kind == Vertex::Kind::Specular ? 0.0 : fwd * pick * L.density.lightSampling;
    const double sum = U + N + rev;
    return {U / sum, N / sum, rev / sum};
}

/// The weights as spbpm-mis computes them: the backward path's and the forward
/// ray's running quantities, each along its own path.
Weights incrementalWeights(const std::vector<Vertex>& x, Vec3 wo, const LightEnd& L, float pick, double AN, bool canHit) {
    const size_t last = x.size() - 1;
    auto dir = [&](size_t i, size_t j) { return normalize(x[j].p - x[i].p); };
    auto dist = [&](size_t i, size_t j) { return double(length(x[j].p - x[i].p)); };
    auto into = [&](size_t i) { return i == 0 ? wo : dir(i, i - 1); };
    auto outOf = [&](size_t i) { return i == last ? L.toLight : dir(i, i + 1); };
    Weights w{0, 0, 0};

    BackwardPathMis camera;
    camera.leavePhoton(AN, float(x[0].pdf(wo, dir(0, 1))), float(x[0].cosine(dir(0, 1))));
    for (size_t i = 1; i <= last; ++i) {
        camera.arrive(dist(i - 1, i), float(x[i].cosine(dir(i, i - 1))), false);
        if (i < last) camera.scatter(float(x[i].pdf(into(i), outOf(i))), float(x[i].pdf(outOf(i), into(i))),
                                     float(x[i].cosine(outOf(i))));
    }
    // Light sampled at x_{k-1} (sampleDirectLight's weight).
    if (x[last].kind != Vertex::Kind::Specular) {
        REQUIRE(camera.lightSampleMerges());
        LightSample ls;
        ls.density = L.density;
        ls.distance2 = float(L.d2);
        const double bsdf = canHit ? x[last].pdf(into(last), L.toLight) / (pick * L.neePdf) : 0.0;
        w.N = balanceWeight(bsdf + camera.lightSampleRatio(ls, float(x[last].pdf(L.toLight, into(last))),
                                                            float(x[last].cosine(L.toLight))));
    }
    // The emitter hit (emissionSeen's weight).
    if (canHit) {
        const double pdf = x[last].pdf(into(last), L.toLight);
        camera.scatter(float(pdf), float(x[last].pdf(L.toLight, into(last))), float(x[last].cosine(L.toLight)));
        camera.arrive(std::sqrt(L.d2), L.density.cosine, L.density.atInfinity);
        REQUIRE(camera.emissionMerges());
        const double nee = x[last].kind == Vertex::Kind::Specular ? 0.0 : pick * L.neePdf / pdf;
        w.U = balanceWeight(nee + camera.emissionRatio(L.density, pick));
    }
    // The forward ray, from the light to the photon.
    ForwardRayMis light;
    light.arriveFromLight(L.density, pick, L.d2, float(x[last].cosine(L.toLight)), x[last].kind != Vertex::Kind::Specular);
    for (size_t i = last; i >= 1; --i) {
        light.scatter(float(x[i].pdf(outOf(i), into(i))), float(x[i].pdf(into(i), outOf(i))), float(x[i].cosine(into(i))));
        if (i > 1) light.arrive(float(x[i - 1].cosine(dir(i - 1, i))));
    }
    float atPhoton;
    if (x[0].kind == Vertex::Kind::Medium) {
        atPhoton = light.alongSegment();  // a beam
    } else {
        light.arrive(float(x[0].cosine(dir(0, 1))));
        atPhoton = light.atVertex();
    }
    w.M = mergeWeight(float(x[0].pdf(wo, dir(0, 1))), atPhoton, float(AN));
    return w;
}

}  // namespace

TEST_CASE("path mis: on random paths the three weights are the balance heuristic's and sum to 1", "[mis]") {
    TestLights lights;
    Rng rng(2024);
    int checked[5] = {};
    for (int trial = 0; trial < 20000; ++trial) {
        const size_t lightIndex = size_t(trial) % lights.lights.size();
        const Light& light = *lights.lights[lightIndex];
        const size_t vertices = 2 + size_t(rng.uniform() * 5);  // x_1 .. x_{k-1}: k from 3 to 7
        std::vector<Vertex> x;
        Vertex first = randomVertex(rng, false);  // the photon's vertex is never specular
        x.push_back(first);
        for (size_t i = 1; i < vertices; ++i) x.push_back(randomVertex(rng, true));
        const Vec3 wo = randomUnit(rng);
        const LightEnd L = lightEnd(light, x.back().p, rng);
        if (!(L.density.direction > 0)) continue;  // outside a spot light's cone: no path
        const float pick = 0.2f + 0.8f * rng.uniform();
        const double AN = std::exp(8 * rng.uniform() - 6);  // A N from 0.0025 to 7
        const bool canHit = L.density.cosine > 0;

        const Weights defined = definedWeights(x, wo, L, pick, AN, canHit);
        const Weights computed = incrementalWeights(x, wo, L, pick, AN, canHit);
        INFO("trial " << trial << ", light " << lightIndex << ", k " << vertices + 1 << ": defined " << defined.U << " "
                      << defined.N << " " << defined.M << ", computed " << computed.U << " " << computed.N << " "
                      << computed.M);
        CHECK(computed.U + computed.N + computed.M == Approx(1).epsilon(1e-4));
        CHECK(computed.U == Approx(defined.U).margin(1e-5).epsilon(1e-4));
        CHECK(computed.N == Approx(defined.N).margin(1e-5).epsilon(1e-4));
        CHECK(computed.M == Approx(defined.M).margin(1e-5).epsilon(1e-4));
        ++checked[lightIndex];
    }
    for (int c : checked) CHECK(c > 1000);  // a spot light reaches fewer
}

TEST_CASE("path mis: a merge weighs 1 without a photon's density, and a non-finite ratio weighs 0", "[mis]") {
    CHECK(balanceWeight(0) == 1);
    CHECK(balanceWeight(1) == 0.5f);
    CHECK(balanceWeight(INFINITY) == 0);
    CHECK(balanceWeight(std::nan("")) == 0);
    BackwardPathMis none;
    CHECK(!none.active());
    CHECK(!none.emissionMerges());
    CHECK(!none.lightSampleMerges());
}

TEST_CASE("path mis: each technique alone renders the same image as the estimator it leaves", "[mis][agreement]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    const RenderSettings base = RenderSettings::ofScene(*scene);
    auto withIntegrator = [&](IntegratorType type) {
        RenderSettings s = base;
        s.integrator = type;
        s.seed = type == IntegratorType::SpbpmMis ? 7 : 1;  // independent of the estimator it is compared with
        s.spbpm.initialRadiusPixels *= 64.0 / 256.0;  // the world radius of the full-size render
        s.spbpm.techniqueBudget = TechniqueBudgetKind::Fixed;  // each technique as set below
        return s;
    };
    SECTION("no path goes on past its photon's direct light: SPBPM, every merge weighing 1") {
        RenderSettings merges = withIntegrator(IntegratorType::SpbpmMis);
        merges.spbpm.pathContinuation = 0;
        test::checkEstimatesAgree(test::renderBlocks(*scene, withIntegrator(IntegratorType::Spbpm), 200, 16),
                                  test::renderBlocks(*scene, merges, 200, 16), "spbpm", "spbpm-mis, no path goes on");
    }
    SECTION("no forward ray: the path tracer") {
        RenderSettings paths = withIntegrator(IntegratorType::SpbpmMis);
        paths.spbpm.forwardRaysPerPixel = 0;  // below the key's range: only a test asks for it
        test::checkEstimatesAgree(test::renderBlocks(*scene, withIntegrator(IntegratorType::PathTracer), 400, 16),
                                  test::renderBlocks(*scene, paths, 400, 16), "pt", "spbpm-mis, no forward ray");
    }
    SECTION("half the paths go on") {
        RenderSettings half = withIntegrator(IntegratorType::SpbpmMis);
        half.spbpm.pathContinuation = 0.5;
        test::checkEstimatesAgree(test::renderBlocks(*scene, withIntegrator(IntegratorType::PathTracer), 400, 16),
                                  test::renderBlocks(*scene, half, 200, 16), "pt", "spbpm-mis, half the paths go on");
    }
}
