// SPBPM and spbpm-mis against the plain path tracer on the project's Cornell box: the same
// scene code, two independent estimators; their means must agree within noise.
#include <catch2/catch.hpp>
#include "render_check.h"

using namespace spbpm;

TEST_CASE("SPBPM and the path tracer agree on the Cornell box", "[agreement]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    // The radius of the full 256 x 256 render, in world units: the photon estimate's
    // bias (which vanishes only as the radius shrinks) then stays below this test's
    // noise, as it does in a real render.
    test::checkIntegratorsAgree(*scene, 400, 200, 16, 64.0 / 256.0);
}

TEST_CASE("spbpm-mis and the path tracer agree on the Cornell box", "[agreement][mis]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    // With its budget: each iteration runs the forward rays and the continuation it chooses.
    test::checkIntegratorsAgree(*scene, 400, 200, 16, 64.0 / 256.0, {}, IntegratorType::SpbpmMis, TechniqueBudgetKind::Auto);
}

TEST_CASE("SPBPM and the path tracer agree on a Cornell box of rough metal and glass", "[agreement][glossy]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64, test::kGlossyCornellBox);
    test::checkIntegratorsAgree(*scene, 1600, 800, 16, 64.0 / 256.0);
}

TEST_CASE("spbpm-mis and the path tracer agree on a Cornell box of rough metal and glass", "[agreement][glossy][mis]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64, test::kGlossyCornellBox);
    // The fixed mix (4 forward rays, every path going on): the weights of glossy
    // photons and of paths through near-specular vertices, not the budget's choice.
    test::checkIntegratorsAgree(*scene, 1600, 800, 16, 64.0 / 256.0, {}, IntegratorType::SpbpmMis, TechniqueBudgetKind::Fixed);
}
