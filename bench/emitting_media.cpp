// bench/emitting_media: whether each integrator renders emitting media right,
// with the power to see a 2 % error, and what it costs.
//
//   spbpm-bench-emitting-media [--iterations N] [--reference-iterations M] [--size S]
//
// 1. The glowing ball (bench/glowing_ball.h) against its closed form: for the
//    path tracer, SPBPM and spbpm-mis, the image's mean against the exact one,
//    the largest |z| over blocks of 16 x 16 pixels (z = error / standard error),
//    the largest block standard error relative to the block (4 of them is the
//    bias the check could miss), and seconds per iteration.
// 2. The closed room of emitting walls with a block of glowing fog in it
//    (tests/scenes/rooms/glowing-fog.yaml), where every pixel is 2: the same figures.
// 3. The fireball lighting a room (scenes/fireball/scene.yaml, where no other
//    renderer reads the grids, so the path tracer at M iterations is the
//    reference): SPBPM and spbpm-mis against it, the same figures, the
//    standard error of each difference relative to its block.
// Iterations are independent estimates, so their spread gives each block's
// standard error (integrators/block_estimates.h).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include "glowing_ball.h"
#include "integrators/block_estimates.h"

using namespace spbpm;

namespace {

constexpr int kBlock = 16;

struct Run {
    BlockEstimates blocks;
    double secondsPerIteration;
};

Run render(const Scene& scene, IntegratorType integrator, int iterations, double radiusScale) {
    RenderSettings s = RenderSettings::ofScene(scene);
    s.integrator = integrator;
    s.spbpm.initialRadiusPixels *= radiusScale;
    const auto start = std::chrono::steady_clock::now();
    BlockEstimates b = renderBlocks(scene, s, iterations, kBlock);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return {std::move(b), seconds / iterations};
}

/// Prints one line: the image means, the largest |z| and relative standard error
/// over blocks (of the difference against `reference`, whose own error adds).
void report(const char* name, const Run& run, const std::vector<Estimate>& reference, const Estimate& referenceImage) {
    double zMax = 0, seMax = 0;
    for (size_t b = 0; b < reference.size(); ++b) {
        const Estimate& e = run.blocks.blocks[b];
        const double se = std::hypot(e.standardError, reference[b].standardError);
        zMax = std::max(zMax, std::abs(e.mean - reference[b].mean) / se);
        seMax = std::max(seMax, se / std::max(reference[b].mean, 1e-30));
    }
    const Estimate& w = run.blocks.whole;
    std::printf("  %-10s image %.5f +- %.5f (reference %.5f, ratio %.4f)  max |z| %.2f over %zu blocks  "
                "max block se %.2f %%  %.3f s/iteration\n",
                name, w.mean, w.standardError, referenceImage.mean, w.mean / referenceImage.mean, zMax, reference.size(),
                100 * seMax, run.secondsPerIteration);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Emitting media: each integrator against the closed form of a glowing ball and against the path tracer on the fireball."};
    int iterations = 256, referenceIterations = 1024, size = 32;
    app.add_option("--iterations", iterations, "iterations of each render (default 256)");
    app.add_option("--reference-iterations", referenceIterations, "the path tracer's, for the fireball (default 1024)");
    app.add_option("--size", size, "the films' side in pixels (default 32)");
    CLI11_PARSE(app, argc, argv);
    const struct {
        const char* name;
        IntegratorType type;
    } integrators[] = {{"pt", IntegratorType::PathTracer}, {"spbpm", IntegratorType::Spbpm}, {"spbpm-mis", IntegratorType::SpbpmMis}};

    auto ball = Scene::fromText(glowing_ball::sceneText(size), "glowing-ball.yaml");
    const std::vector<double> exact = glowing_ball::exactBlocks(*ball, kBlock);
    std::vector<Estimate> exactBlocks;
    double exactImage = 0;
    for (double e : exact) exactBlocks.push_back({e, 0});
    for (size_t b = 0; b < exact.size(); ++b) exactImage += exact[b] / double(exact.size());  // blocks of equal size
    std::printf("glowing ball, %d x %d, %d iterations, against its closed form:\n", size, size, iterations);
    for (const auto& i : integrators) report(i.name, render(*ball, i.type, iterations, 1), exactBlocks, {exactImage, 0});

    auto room = Scene::load(std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/rooms/glowing-fog.yaml");
    const Run probe = render(*room, IntegratorType::PathTracer, 2, 1);
    const std::vector<Estimate> two(probe.blocks.blocks.size(), Estimate{2, 0});
    std::printf("glowing room (tests/scenes/rooms/glowing-fog.yaml, 32 x 32), %d iterations, against its exact 2:\n", iterations);
    for (const auto& i : integrators) report(i.name, render(*room, i.type, iterations, 1), two, {2, 0});

    const std::string fireballPath = std::string(SPBPM_SOURCE_DIR) + "/scenes/fireball/scene.yaml";
    std::ifstream file(fireballPath);
    std::stringstream text;
    text << file.rdbuf();
    const std::string film = "width: " + std::to_string(size) + "\n  height: " + std::to_string(size);
    auto fireball = Scene::fromText(std::regex_replace(text.str(), std::regex("width: 256\n  height: 256"), film), fireballPath);
    const double radiusScale = double(size) / 256;  // the full-size render's world radius
    const Run reference = render(*fireball, IntegratorType::PathTracer, referenceIterations, 1);
    std::printf("fireball, %d x %d, %d iterations, against the path tracer at %d (%.3f s/iteration):\n", size, size, iterations,
                referenceIterations, reference.secondsPerIteration);
    for (const auto& i : integrators)
        if (i.type != IntegratorType::PathTracer)
            report(i.name, render(*fireball, i.type, iterations, radiusScale), reference.blocks.blocks, reference.blocks.whole);
    return 0;
}
