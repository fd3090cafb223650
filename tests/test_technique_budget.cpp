// spbpm-mis's technique budget (integrators/spbpm/technique_budget.h): the
// forward rays and the continuation of each iteration, chosen from a pilot's
// variances and costs, against closed forms, against scenes whose better
// technique is known, and in the record of a render.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include "integrators/render_loop.h"
#include "integrators/spbpm/radius_schedule.h"
#include "integrators/spbpm/technique_budget.h"
#include "output/stats_json.h"
#include "render_check.h"

using namespace spbpm;

namespace {

constexpr double kAlpha = 2.0 / 3.0;

/// A pilot whose merges have variance a + b / m at each continuation in
/// `cheap` (and 1000 times that at the others), backward cost B, a forward ray
/// cost R; the path tracer variance Vpt at cost Bpt.
std::vector<PilotConfig> pilot(double a, double b, double B, double R, double Vpt, double Bpt, double cheap) {
    std::vector<PilotConfig> configs{{{0, 1}, Vpt, Bpt, 0, 0}};
    for (double q : {0.0, 0.25, 1.0})
        for (double m : {0.25, 1.0, 4.0})
            configs.push_back({{m, q}, (a + b / m) * (q == cheap ? 1 : 1000), B, R, 0});
    return configs;
}

/// Of n on the budget's grid, the one of least (a + b / (n f)) (B + n R).
double bestOnGrid(double a, double b, double B, double R, double f) {
    double best = 0, least = INFINITY;
    for (double n = 0.25; n <= 32; n *= 2)
        if (double e = (a + b / (n * f)) * (B + n * R); e < least) least = e, best = n;
    return best;
}

RenderSettings settingsOf(const std::string& render) {
    return RenderSettings::ofScene(*Scene::fromText(
        "camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}\nrender: " + render + "\nshapes:\n  - {type: rectangle}\n",
        "/tmp/spbpm-tests/technique-budget.yaml"));
}

}  // namespace

TEST_CASE("technique budget: each iteration takes the mix of least variance times cost", "[mis][budget]") {
    SECTION("the merges' optimum n = sqrt(b B / (a R f)), on the grid, growing as the kernels shrink") {
        // Where n f >= 4 the budget's model of V is a + b / m itself.
        const double a = 1, b = 10, B = 10, R = 1;
        const TechniqueBudget budget = TechniqueBudget::fromPilot(pilot(a, b, B, R, 1e6, 5, 1.0), kAlpha);
        double previous = 0;
        for (int64_t index : {0, 5, 50, 500}) {
            const double f = radiusSquaredFactor(index + 1, kAlpha);
            const TechniqueMix mix = budget.mix(index);
            INFO("iteration " << index << ": f " << f << ", n " << mix.forwardRaysPerPixel);
            CHECK(mix.continuation == 1);
            CHECK(mix.forwardRaysPerPixel == bestOnGrid(a, b, B, R, f));
            CHECK(mix.forwardRaysPerPixel >= previous);
            previous = mix.forwardRaysPerPixel;
        }
        CHECK(budget.mix(0).forwardRaysPerPixel == 8);  // sqrt(100) = 10: 8 on the grid
    }
    SECTION("the continuation whose merges are cheapest in variance") {
        for (double q : {0.0, 0.25, 1.0})
            CHECK(TechniqueBudget::fromPilot(pilot(1, 10, 10, 1, 1e6, 5, q), kAlpha).mix(0).continuation == q);
    }
    SECTION("the path tracer where its variance times cost is least") {
        const TechniqueMix mix = TechniqueBudget::fromPilot(pilot(1, 10, 10, 1, 2, 5, 1.0), kAlpha).mix(0);
        CHECK(mix.forwardRaysPerPixel == 0);  // 2 * 5 against (1 + 10 / 8) * 18 = 40.5 at best
    }
    SECTION("nothing to measure (a black image): the path tracer, not a NaN") {
        const TechniqueMix mix = TechniqueBudget::fromPilot(pilot(0, 0, 10, 1, 0, 5, 1.0), kAlpha).mix(3);
        CHECK(mix.forwardRaysPerPixel == 0);
    }
    SECTION("a fixed budget is what it was given") {
        const TechniqueMix mix = TechniqueBudget::fixed({3, 0.5}).mix(1000);
        CHECK((mix.forwardRaysPerPixel == 3 && mix.continuation == 0.5));
    }
}

TEST_CASE("technique budget: technique_budget is read, and writing n or q fixes them", "[mis][budget][scene]") {
    CHECK(settingsOf("{}").spbpm.techniqueBudget == TechniqueBudgetKind::Auto);
    CHECK(settingsOf("{forward_rays_per_pixel: 2}").spbpm.techniqueBudget == TechniqueBudgetKind::Fixed);
    CHECK(settingsOf("{path_continuation: 0.5}").spbpm.techniqueBudget == TechniqueBudgetKind::Fixed);
    CHECK(settingsOf("{forward_rays_per_pixel: 2, technique_budget: auto}").spbpm.techniqueBudget == TechniqueBudgetKind::Auto);
    CHECK(settingsOf("{technique_budget: fixed}").spbpm.techniqueBudget == TechniqueBudgetKind::Fixed);
    CHECK_THROWS_WITH(settingsOf("{technique_budget: sometimes}"),
                      Catch::Contains("technique-budget.yaml:2") && Catch::Contains("technique_budget"));
}

TEST_CASE("technique budget: the pilot merges caustics, repeats itself, and leaves spbpm alone", "[mis][budget]") {
    auto scene = test::loadProjectScene("scenes/cornell-caustics/scene.yaml", 64);
    RenderSettings s = RenderSettings::ofScene(*scene);
    s.spbpm.continuePaths = true;
    const TechniqueBudget budget = TechniqueBudget::ofRender(*scene, s, s.spbpm);
    REQUIRE(budget.pilot().size() == 10);
    // The caustics under the glass ball are paths a path tracer finds only by
    // chance: its variance is many times that of any configuration that merges.
    const double pathTracer = budget.pilot().front().variance;
    for (size_t c = 1; c < budget.pilot().size(); ++c) {
        INFO("configuration " << c << ": V " << budget.pilot()[c].variance << " against the path tracer's " << pathTracer);
        CHECK(budget.pilot()[c].variance * 10 < pathTracer);
    }
    const TechniqueBudget again = TechniqueBudget::ofRender(*scene, s, s.spbpm);
    for (int64_t index : {0, 10, 100, 1000}) {
        CHECK(budget.mix(index).forwardRaysPerPixel > 0);
        CHECK(again.mix(index).forwardRaysPerPixel == budget.mix(index).forwardRaysPerPixel);
        CHECK(again.mix(index).continuation == budget.mix(index).continuation);
    }
    s.spbpm.continuePaths = false;  // spbpm traces what its settings say
    CHECK(TechniqueBudget::ofRender(*scene, s, s.spbpm).pilot().empty());
    CHECK(TechniqueBudget::ofRender(*scene, s, s.spbpm).mix(7).forwardRaysPerPixel == s.spbpm.forwardRaysPerPixel);
}

TEST_CASE("technique budget: OUT.json says what the first and last iterations ran", "[mis][budget][output]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    RenderSettings settings = RenderSettings::ofScene(*scene);
    settings.integrator = IntegratorType::SpbpmMis;
    settings.iterations = 8;
    settings.spbpm.method = ParallelMethod::Sync;
    FilmAccumulator film = makeFilm(*scene, settings);
    RenderStats stats = renderProgressively(*scene, settings, film);
    auto j = nlohmann::json::parse(statsToJson(stats, "scene.yaml"))["techniques"];
    REQUIRE(j.contains("first_iteration"));
    REQUIRE(j.contains("last_iteration"));
    const double first = j["first_iteration"]["forward_rays_per_pixel"], last = j["last_iteration"]["forward_rays_per_pixel"];
    // Sync traces exactly the planned rays of each iteration.
    CHECK(double(stats.counts.forwardRays) >= std::ceil(std::min(first, last) * 32 * 32) * 8);
    CHECK(double(stats.counts.forwardRays) <= std::ceil(std::max(first, last) * 32 * 32) * 8);
    settings.integrator = IntegratorType::Spbpm;  // spbpm has no budget to report
    FilmAccumulator plain = makeFilm(*scene, settings);
    CHECK_FALSE(nlohmann::json::parse(statsToJson(renderProgressively(*scene, settings, plain), "scene.yaml"))["techniques"]
                    .contains("first_iteration"));
}
