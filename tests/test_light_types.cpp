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

void requireAgreement(const Scene& scene) {
    RenderSettings pt = scene.settings, photon = scene.settings;
    pt.integrator = "pt";
    photon.integrator = "spbpm";
    photon.initialRadiusPixels *= 32.0 / 256.0;  // the radius of a 256 x 256 render, as in the Cornell test
    auto a = test::renderBlocks(scene, pt, 1500, 8);
    auto b = test::renderBlocks(scene, photon, 600, 8);
    INFO("pt " << a.whole.mean << " +- " << a.whole.standardError << ", spbpm " << b.whole.mean << " +- "
               << b.whole.standardError);
    CHECK(test::sigmas(a.whole, b.whole) < 4);
    CHECK(b.whole.standardError < 0.01 * b.whole.mean);
    for (size_t i = 0; i < a.blocks.size(); ++i) {
        INFO("block " << i << ": pt " << a.blocks[i].mean << " +- " << a.blocks[i].standardError << ", spbpm "
                      << b.blocks[i].mean << " +- " << b.blocks[i].standardError);
        CHECK(test::sigmas(a.blocks[i], b.blocks[i]) < 4);
    }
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
