// Ray offsets mean the same at every scene scale: the Cornell box scaled by
// 1e-3 and by 1e5, and the fog box by 1e-3 and 1e4 with its extinction scaled
// by the inverse, render the same image as at scale 1 (radiance does not
// depend on the unit of length, and the fog's optical depths are unchanged).
// Self-intersection acne would darken it; light leaking through corners would
// brighten it; a free-flight sampler that loses precision at extinctions of
// 1e-4 or 1e3 per unit would change the fog.
#include <catch2/catch.hpp>
#include <sstream>
#include "render_check.h"

using namespace spbpm;

namespace {

/// A project scene with every shape, and the camera, scaled by s; `edits` are
/// applied first (the scene's other lengths: an extinction).
std::unique_ptr<Scene> sceneScaledBy(const char* path, double s, int size,
                                     std::vector<std::pair<std::string, std::string>> edits = {}) {
    std::ostringstream scale, origin;
    scale << "transform: [{scale: " << s << "}, ";
    origin << "origin: [0, 0, " << 3.9 * s << "]";
    edits.push_back({"transform: \\[", scale.str()});
    edits.push_back({"origin: \\[0, 0, 3.9\\]", origin.str()});
    return test::loadProjectScene(path, size, edits);
}

/// Each integrator's render at every scale agrees with its render at scale 1,
/// over the image and in every 8x8 block.
void checkScaleInvariance(const char* path, std::vector<double> scales, int iterations,
                          const std::function<std::vector<std::pair<std::string, std::string>>(double)>& edits) {
    for (const char* integrator : {"pt", "spbpm"}) {
        auto reference = sceneScaledBy(path, 1, 32, edits(1));
        RenderSettings settings = RenderSettings::ofScene(*reference);
        settings.integrator = *kIntegratorNames.find(integrator);
        settings.spbpm.initialRadiusPixels *= 32.0 / 256.0;  // the full render's radius in world units
        auto base = test::renderBlocks(*reference, settings, iterations, 8);
        for (double s : scales) {
            auto scene = sceneScaledBy(path, s, 32, edits(s));
            RenderSettings independent = settings;
            independent.seed = settings.seed + 1;  // independent samples, so the errors add
            auto scaled = test::renderBlocks(*scene, independent, iterations, 8);
            INFO(path << ", " << integrator << " at scale " << s << ": " << scaled.whole.mean << " +- "
                      << scaled.whole.standardError << " against " << base.whole.mean << " +- " << base.whole.standardError);
            CHECK(test::sigmas(scaled.whole, base.whole) < 4);
            CHECK(scaled.whole.standardError < 0.01 * base.whole.mean);  // the check has power
            for (size_t b = 0; b < base.blocks.size(); ++b) {
                INFO("block " << b << ": " << scaled.blocks[b].mean << " against " << base.blocks[b].mean);
                CHECK(test::sigmas(scaled.blocks[b], base.blocks[b]) < 4);
            }
        }
    }
}

}  // namespace

TEST_CASE("the Cornell box renders the same image from scale 1e-3 to 1e5", "[robustness]") {
    checkScaleInvariance("scenes/cornell-box/scene.yaml", {1e-3, 1e5}, 200, [](double) {
        return std::vector<std::pair<std::string, std::string>>{};
    });
}

TEST_CASE("the fog box renders the same image from scale 1e-3 to 1e4, its extinction scaled by the inverse", "[robustness][media]") {
    checkScaleInvariance("scenes/fog-box/scene.yaml", {1e-3, 1e4}, 800, [](double s) {
        std::ostringstream sigma;
        sigma << "sigma_t: " << 0.8 / s;
        return std::vector<std::pair<std::string, std::string>>{{"sigma_t: \\[0.8, 0.8, 0.8\\]", sigma.str()}};
    });
}
