// SPBPM against the plain path tracer on the project's Cornell box: the same
// scene code, two independent estimators; their means must agree within noise.
#include <catch2/catch.hpp>
#include "render_check.h"

using namespace spbpm;

TEST_CASE("SPBPM and the path tracer agree on the Cornell box", "[agreement]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    RenderSettings pt = scene->settings, photon = scene->settings;
    pt.integrator = "pt";
    photon.integrator = "spbpm";
    // The radius of the full 256 x 256 render, in world units: the photon estimate's
    // bias (which vanishes only as the radius shrinks) then stays below this test's
    // noise, as it does in a real render.
    photon.initialRadiusPixels *= 64.0 / 256.0;
    const int block = 16;
    auto a = test::renderBlocks(*scene, pt, 400, block);
    auto b = test::renderBlocks(*scene, photon, 200, block);
    INFO("pt " << a.whole.mean << " +- " << a.whole.standardError << ", spbpm " << b.whole.mean << " +- "
               << b.whole.standardError);
    CHECK(test::sigmas(a.whole, b.whole) < 4);
    int worst = 0;
    for (size_t i = 0; i < a.blocks.size(); ++i) {
        double s = test::sigmas(a.blocks[i], b.blocks[i]);
        INFO("block " << i << ": pt " << a.blocks[i].mean << " +- " << a.blocks[i].standardError << ", spbpm "
                      << b.blocks[i].mean << " +- " << b.blocks[i].standardError << " (" << s << " sigma)");
        CHECK(s < 4);
        worst = std::max(worst, int(s));
    }
}
