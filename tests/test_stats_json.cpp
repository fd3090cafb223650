// OUT.json: the spec's fields, null for an estimate not yet available, and the
// convergence history of a real (short) render.
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include "integrators/render_loop.h"
#include "output/stats_json.h"
#include "render_check.h"

using namespace spbpm;

TEST_CASE("OUT.json has the spec's fields and the convergence history", "[output]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    RenderSettings settings = RenderSettings::ofScene(*scene);
    settings.iterations = 80;  // the error estimate exists from 64 on
    settings.spbpm.method = ParallelMethod::Sync;  // a fixed count of forward rays per iteration
    FilmAccumulator film = makeFilm(*scene, settings);
    RenderStats stats = renderProgressively(*scene, settings, film);
    auto j = nlohmann::json::parse(statsToJson(stats, "scene.yaml"));
    for (const char* key : {"seconds", "iterations", "forward_rays", "backward_paths", "estimated_error", "method",
                            "threads", "stop_reason", "history"})
        CHECK(j.contains(key));
    CHECK(j["iterations"] == 80);
    CHECK(j["stop_reason"] == "iterations");
    CHECK(j["forward_rays"].get<uint64_t>() == 80 * uint64_t(std::ceil(settings.spbpm.forwardRaysPerPixel * 32 * 32)));
    CHECK(j["backward_paths"] == 80 * 32 * 32);
    CHECK(j["estimated_error"].is_number());
    // the last history point is the end of the render; all are in order
    const auto& h = j["history"];
    REQUIRE(!h.empty());
    CHECK(h.back()["iterations"] == 80);
    for (size_t i = 1; i < h.size(); ++i) {
        CHECK(h[i]["seconds"].get<double>() >= h[i - 1]["seconds"].get<double>());
        CHECK(h[i]["iterations"].get<int64_t>() >= h[i - 1]["iterations"].get<int64_t>());
    }

    stats.estimatedError = INFINITY;  // before the estimate exists
    CHECK(nlohmann::json::parse(statsToJson(stats, "scene.yaml"))["estimated_error"].is_null());
}

TEST_CASE("OUT.json: semisync reports its groups, and every forward ray it traced", "[output][parallel]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    RenderSettings settings = RenderSettings::ofScene(*scene);
    settings.iterations = 20;
    settings.spbpm.method = ParallelMethod::SemiSync;
    settings.threads = 4;
    settings.spbpm.groups = 2;
    FilmAccumulator film = makeFilm(*scene, settings);
    auto j = nlohmann::json::parse(statsToJson(renderProgressively(*scene, settings, film), "scene.yaml"));
    CHECK(j["parallel"]["groups"] == 2);
    CHECK(j["parallel"]["threads_per_group"] == 2);
    CHECK(j["parallel"]["photon_budget"] == 32 * 32);
    // Each group traces its quota (4 rays per pixel of its mask), more while it
    // waits to close its maps, and more for the others' maps once its phase is
    // done; the masks cover the image once per iteration.
    const auto& p = j["parallel"];
    CHECK(j["forward_rays"].get<uint64_t>() ==
          20 * 4 * 32 * 32 + p["close_wait_rays"].get<uint64_t>() + p["help_rays"].get<uint64_t>());
    CHECK(j["backward_paths"] == 20 * 32 * 32);
}

TEST_CASE("OUT.json: the techniques' light adds up to the light beyond the photons' direct light", "[output][mis]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    for (IntegratorType integrator : {IntegratorType::SpbpmMis, IntegratorType::Spbpm, IntegratorType::PathTracer}) {
        RenderSettings settings = RenderSettings::ofScene(*scene);
        settings.integrator = integrator;
        settings.iterations = 16;
        settings.spbpm.techniqueBudget = TechniqueBudgetKind::Fixed;  // every path going on: both kinds of technique run
        FilmAccumulator film = makeFilm(*scene, settings);
        auto j = nlohmann::json::parse(statsToJson(renderProgressively(*scene, settings, film), "scene.yaml"));
        // The Cornell box has no caustics and no medium: what merges and the
        // paths going on add is its indirect light, all of it.
        double indirect = 0;
        for (const Rgb& p : film.componentImage(LightComponent::Indirect).pixels) indirect += double(luminance(p));
        indirect *= 16;
        const auto& t = j["techniques"];
        const double merged = t["merged_light"], paths = t["path_light"];
        INFO(kIntegratorNames.name(integrator) << ": merged " << merged << ", paths " << paths << ", indirect " << indirect);
        if (integrator == IntegratorType::PathTracer) {
            CHECK(merged == 0);
            CHECK(paths == 0);
            CHECK(t["merged_share"].is_null());
            continue;
        }
        CHECK(merged + paths == Approx(indirect).epsilon(1e-4));
        if (integrator == IntegratorType::Spbpm) CHECK(t["merged_share"] == 1.0);
        else CHECK((t["merged_share"] > 0.01 && t["merged_share"] < 0.99));  // both kinds of technique count
    }
}
