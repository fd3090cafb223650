// SPBPM against the path tracer on a scene with every light type and shape of
// the format (tests/scenes/every-light.yaml): point, spot, directional, sky, a
// two-sided disk and a sphere emitter; an OBJ with vertex normals, glass, mirror.
//
// The path tracer cannot find light that leaves a point, spot or directional
// light and reaches a diffuse surface through glass or a mirror: no path it
// samples can hit a delta light. SPBPM's forward rays carry that light, so the
// two are compared on the scene without its glass and mirror (every light), and
// on the scene without its delta lights (glass and mirror included).
#include <catch2/catch.hpp>
#include "render_check.h"

using namespace spbpm;

namespace {

void requireAgreement(const Scene& scene, IntegratorType photon = IntegratorType::Spbpm, int photonIterations = 600) {
    // The radius of a 256 x 256 render, as in the Cornell test.
    auto r = test::checkIntegratorsAgree(scene, 1500, photonIterations, 8, 32.0 / 256.0, {}, photon);
    CHECK(r.spbpm.whole.standardError < 0.01 * r.spbpm.whole.mean);
}

const char* kScene = "tests/scenes/every-light.yaml";

}  // namespace

TEST_CASE("SPBPM and the path tracer agree with every light type", "[agreement]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{name: (mirror|glass)-ball[^\\n]*\\n", ""}});
    REQUIRE(scene->lights.size() == 6);
    requireAgreement(*scene);
}

TEST_CASE("SPBPM and the path tracer agree through glass and mirrors with area lights and the sky", "[agreement]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{type: (spot|point|directional)[^\\n]*\\n", ""}});
    REQUIRE(scene->lights.size() == 3);
    requireAgreement(*scene);
}

TEST_CASE("SPBPM and the path tracer agree under an environment map, through glass and mirrors", "[agreement][lights]") {
    // The sky replaced by Mitsuba's envmap of a sky with a sun (tests/scenes/textures/sky.exr),
    // turned: forward rays leave the map by its importance, and the sun's light
    // reaches the floor through the glass ball as a caustic.
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{type: (spot|point|directional)[^\\n]*\\n", ""},
                                                     {"\\{type: constant, radiance: 0.05\\}",
                                                      "{type: envmap, filename: textures/sky.exr, scale: 0.04, "
                                                      "transform: [{rotate: {axis: [0, 1, 0], angle: 120}}, {rotate: {axis: [1, 0, 0], angle: -20}}]}"}});
    REQUIRE(scene->environments.size() == 1);
    REQUIRE(scene->lights.size() == 3);
    // the sun's caustic under the glass ball is SPBPM's noisiest block: at 600
    // iterations its error came within 2 % of the bound that sees a 2 % bias
    requireAgreement(*scene, IntegratorType::Spbpm, 1200);
}

TEST_CASE("SPBPM-MIS and the path tracer agree with every light type", "[agreement][mis]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{name: (mirror|glass)-ball[^\\n]*\\n", ""}});
    requireAgreement(*scene, IntegratorType::SpbpmMis);
}

TEST_CASE("SPBPM-MIS and the path tracer agree through glass and mirrors with area lights and the sky", "[agreement][mis]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{type: (spot|point|directional)[^\\n]*\\n", ""}});
    requireAgreement(*scene, IntegratorType::SpbpmMis);
}
