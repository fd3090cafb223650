// bench/medium_cliff: no slow-down cliff from a thin dense medium. A sheet of
// smoke one voxel thick and of extinction 1e4 per unit hangs in front of the
// Cornell box's red wall, in a grid that spans the whole box; the rest of the
// grid is empty. A tracker whose majorant were the grid's maximum would take
// some 10^4 null collisions per unit of length everywhere in the box; with the
// majorant grid's local maxima (media/majorant.h) the empty region costs a few
// DDA steps per ray.
//
//   spbpm-bench-medium-cliff [--iterations N] [--threads N] [--size PIXELS] [--albedo A]
//
// Prints, for the same camera and iterations, the seconds per iteration and
// the rays per second of SPBPM and of the path tracer with no medium, with the
// sheet, and with the same extinction filling the whole box (the slow case,
// for scale), and the ratios to no medium.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include "integrators/render_loop.h"
#include "media/density_grid.h"
#include "scene/scene.h"

using namespace spbpm;

namespace {

constexpr int kVoxels = 64;  // across the box [-1, 1]^3

/// A grid over the box, density 1 where `dense(x)` (x the voxel's index along
/// the box's width), else 0.
std::string writeGrid(const std::filesystem::path& folder, const std::string& name, bool (*dense)(int)) {
    std::vector<float> values(size_t(kVoxels) * kVoxels * kVoxels, 0.0f);
    for (int z = 0; z < kVoxels; ++z)
        for (int y = 0; y < kVoxels; ++y)
            for (int x = 0; x < kVoxels; ++x)
                if (dense(x)) values[size_t(x + kVoxels * (y + kVoxels * z))] = 1.0f;
    const std::string path = (folder / (name + ".vdb")).string();
    const double voxel = 2.0 / kVoxels;
    writeDensityGrid(path, "density", {0, 0, 0}, {kVoxels, kVoxels, kVoxels}, values, voxel,
                     Vec3(float(-1 + voxel / 2)), true);
    return path;
}

/// The Cornell box at size^2, with a vdb medium inside (when grid is not empty).
std::unique_ptr<Scene> cornellBox(int size, const std::string& grid, double scale, double albedo) {
    const std::string path = std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-box/scene.yaml";
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = std::regex_replace(text.str(), std::regex("width: 256"), "width: " + std::to_string(size));
    yaml = std::regex_replace(yaml, std::regex("height: 256"), "height: " + std::to_string(size));
    if (!grid.empty()) {
        std::ostringstream medium;
        medium << "  bounds: {type: null}\nmedia:\n  smoke: {type: vdb, file: " << grid << ", scale: " << scale
               << ", albedo: " << albedo << "}\n";
        yaml = std::regex_replace(yaml, std::regex("\nshapes:\n"),
                                  "\n" + medium.str() + "shapes:\n  - {name: smoke-bounds, type: cube, material: bounds, "
                                                        "interior: smoke, transform: [{scale: 0.998}]}\n");
    }
    return Scene::fromText(yaml, path);
}

struct Timing {
    double secondsPerIteration, raysPerSecond;
};

Timing time(const Scene& scene, RenderSettings settings) {
    FilmAccumulator film = makeFilm(scene, settings);
    const RenderStats s = renderProgressively(scene, settings, film);
    return {s.seconds / double(s.iterations), double(s.counts.totalRays()) / s.seconds};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"spbpm-bench-medium-cliff: a thin dense medium must not make an empty region slow"};
    int64_t iterations = 16;
    int threads = 0, size = 128;
    double albedo = 0.8;
    app.add_option("--iterations", iterations, "Iterations per render")->check(CLI::PositiveNumber);
    app.add_option("--threads", threads, "Threads (0 = every core)");
    app.add_option("--size", size, "Film width and height")->check(CLI::Range(8, 4096));
    app.add_option("--albedo", albedo, "The medium's albedo (0: light that enters the sheet ends there)")->check(CLI::Range(0.0, 1.0));
    CLI11_PARSE(app, argc, argv);
    try {
        const auto folder = std::filesystem::temp_directory_path() / "spbpm-bench-medium-cliff";
        std::filesystem::create_directories(folder);
        const std::string sheet = writeGrid(folder, "sheet", [](int x) { return x == 2; });
        const std::string full = writeGrid(folder, "full", [](int) { return true; });
        struct Case {
            const char* name;
            std::unique_ptr<Scene> scene;
        } cases[] = {{"no medium", cornellBox(size, "", 0, albedo)},
                     {"a sheet of extinction 1e4, one voxel thick", cornellBox(size, sheet, 1e4, albedo)},
                     {"extinction 1e4 filling the box", cornellBox(size, full, 1e4, albedo)}};
        std::printf("%-44s %-7s %14s %12s %9s\n", "medium", "method", "s/iteration", "rays/s", "x time");
        for (const char* integrator : {"spbpm", "pt"}) {
            double base = 0;
            for (const Case& c : cases) {
                RenderSettings s = RenderSettings::ofScene(*c.scene);
                s.integrator = *kIntegratorNames.find(integrator);
                s.iterations = iterations;
                s.threads = threads;
                const Timing t = time(*c.scene, s);
                if (base == 0) base = t.secondsPerIteration;
                std::printf("%-44s %-7s %14.4f %12.3g %9.2f\n", c.name, integrator, t.secondsPerIteration,
                            t.raysPerSecond, t.secondsPerIteration / base);
            }
        }
        std::filesystem::remove_all(folder);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm-bench-medium-cliff: %s\n", e.what());
        return 1;
    }
    return 0;
}
