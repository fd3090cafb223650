// Ray offsets mean the same at every scene scale: the Cornell box scaled by 1e-3
// and by 1e5 renders the same image as at scale 1 (radiance does not depend on
// the unit of length). Self-intersection acne would darken it; light leaking
// through corners would brighten it.
#include <catch2/catch.hpp>
#include <sstream>
#include "render_check.h"

using namespace spbpm;

namespace {

std::unique_ptr<Scene> cornellBoxScaledBy(double s, int size) {
    std::ostringstream scale, origin;
    scale << "transform: [{scale: " << s << "}, ";
    origin << "origin: [0, 0, " << 3.9 * s << "]";
    return test::loadProjectScene("scenes/cornell-box/scene.yaml", size,
                                  {{"transform: \\[", scale.str()}, {"origin: \\[0, 0, 3.9\\]", origin.str()}});
}

}  // namespace

TEST_CASE("the Cornell box renders the same image from scale 1e-3 to 1e5", "[robustness]") {
    for (const char* integrator : {"pt", "spbpm"}) {
        auto reference = cornellBoxScaledBy(1, 32);
        RenderSettings settings = reference->settings;
        settings.integrator = integrator;
        settings.initialRadiusPixels *= 32.0 / 256.0;  // the full render's radius in world units
        auto base = test::renderBlocks(*reference, settings, 200, 8);
        for (double s : {1e-3, 1e5}) {
            auto scene = cornellBoxScaledBy(s, 32);
            RenderSettings independent = settings;
            independent.seed = settings.seed + 1;  // independent samples, so the errors add
            auto scaled = test::renderBlocks(*scene, independent, 200, 8);
            INFO(integrator << " at scale " << s << ": " << scaled.whole.mean << " +- " << scaled.whole.standardError
                            << " against " << base.whole.mean << " +- " << base.whole.standardError);
            CHECK(test::sigmas(scaled.whole, base.whole) < 4);
            CHECK(scaled.whole.standardError < 0.01 * base.whole.mean);  // the check has power
            for (size_t b = 0; b < base.blocks.size(); ++b) {
                INFO("block " << b << ": " << scaled.blocks[b].mean << " against " << base.blocks[b].mean);
                CHECK(test::sigmas(scaled.blocks[b], base.blocks[b]) < 4);
            }
        }
    }
}
