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

namespace {

/// A Cornell box of other materials (edits to the project's scene, 64 x 64, the
/// photon radius a full render's): SPBPM and spbpm-mis against one path-traced
/// reference, spbpm-mis with its fixed mix (4 forward rays, every path going on),
/// whose weights are then those of photons and paths on these materials, not a budget's choice.
void checkCornellVariantAgrees(const std::vector<std::pair<std::string, std::string>>& edits) {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64, edits);
    test::checkIntegratorsAgree(*scene, 1600, 800, 16, 64.0 / 256.0, {IntegratorType::Spbpm, IntegratorType::SpbpmMis});
}

}  // namespace

TEST_CASE("SPBPM and spbpm-mis agree with the path tracer on a Cornell box of rough metal and glass", "[agreement][glossy][mis]") {
    checkCornellVariantAgrees(test::kGlossyCornellBox);
}

TEST_CASE("SPBPM and spbpm-mis agree with the path tracer on a Cornell box of smooth plastics and masks",
          "[agreement][mixed][mis]") {
    // the merge weights of photons on a part of a material
    checkCornellVariantAgrees(test::kLayeredCornellBox);
}

TEST_CASE("SPBPM and spbpm-mis agree with the path tracer on a Cornell box of normal and bump maps",
          "[agreement][normalmap][mis]") {
    // photons in bent frames, forward rays that draw their views in them, and the
    // merge weights of photons whose BSDF is not symmetric
    checkCornellVariantAgrees(test::kBumpyCornellBox);
}

TEST_CASE("SPBPM and spbpm-mis agree with the path tracer on a Cornell box of principled materials",
          "[agreement][principled][mis]") {
    // photons on every lobe of Mitsuba's principled, backward paths through its near-specular transmission
    checkCornellVariantAgrees(test::kPrincipledCornellBox);
}
