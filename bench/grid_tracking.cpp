// bench/grid_tracking: what tracking through a scene's media costs per ray, the
// part of beam queries and shadow rays that the density grid decides.
//
//   spbpm-bench-grid-tracking [SCENE] [--rays N] [--seed S]
//
// For each medium of the scene (default scenes/smoke/scene.yaml): chords
// between two uniform points of the bounds of the shapes that hold it, the same
// chords for every run. Prints the nanoseconds per free flight (delta tracking
// to the first real collision, as a beam query's path: media_tracing.h) and per
// transmittance (ratio tracking, as a shadow ray), one thread, and the means of
// the collision fraction and the transmittance, which must agree within their
// standard errors between two builds that render the same image. It uses only
// the Medium interface, so it builds on any version: compare two builds, run
// one after the other on the same machine.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>
#include "core/random.h"
#include "core/warp.h"
#include "media/tracking.h"
#include "scene/scene.h"

using namespace spbpm;

namespace {

struct Chord {
    Vec3 o, d;
    float length;
};

std::vector<Chord> chordsIn(const Bounds3& box, int count, uint64_t seed) {
    Rng rng(seed);
    auto point = [&] {
        return Vec3(box.lower.x + (box.upper.x - box.lower.x) * rng.uniform(), box.lower.y + (box.upper.y - box.lower.y) * rng.uniform(),
                    box.lower.z + (box.upper.z - box.lower.z) * rng.uniform());
    };
    std::vector<Chord> chords;
    while (int(chords.size()) < count) {
        const Vec3 a = point(), b = point();
        const float length = spbpm::length(b - a);
        if (length > 0) chords.push_back({a, (b - a) / length, length});
    }
    return chords;
}

struct Figures {
    double nsPerRay, mean, standardError;
};

/// Runs f(chord, rng) -> a value over every chord: its time per chord, and the values' mean.
template <typename F>
Figures timeOver(const std::vector<Chord>& chords, uint64_t seed, F f) {
    Rng rng(seed);
    double sum = 0, sumSq = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const Chord& c : chords) {
        const double v = f(c, rng);
        sum += v;
        sumSq += v * v;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double n = double(chords.size()), mean = sum / n;
    return {1e9 * seconds / n, mean, std::sqrt(std::max(0.0, sumSq / n - mean * mean) / n)};
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Nanoseconds per free flight and per transmittance through each medium of a scene."};
    std::string scenePath = std::string(SPBPM_SOURCE_DIR) + "/scenes/smoke/scene.yaml";
    int rays = 400000;
    uint64_t seed = 1;
    app.add_option("scene", scenePath, "the scene (default: scenes/smoke/scene.yaml)");
    app.add_option("--rays", rays, "chords per medium (default 400000)")->check(CLI::PositiveNumber);
    app.add_option("--seed", seed, "the chords' and the tracking's seed (default 1)");
    CLI11_PARSE(app, argc, argv);

    std::unique_ptr<Scene> scene;
    try {
        scene = Scene::load(scenePath);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm-bench-grid-tracking: %s\n", e.what());
        return 1;
    }
    std::printf("%-16s %12s %10s %22s %12s %22s\n", "medium", "free flight", "", "collided", "ratio", "transmittance");
    for (const auto& medium : scene->media) {
        Bounds3 box;
        for (const Shape& shape : scene->shapes)
            if (shape.interior == medium.get()) box.extend(shape.bounds());
        if (box.empty()) continue;  // held by no shape
        const std::vector<Chord> chords = chordsIn(box, rays, seed);
        // Untimed once, so that both timed runs find the grid in cache alike.
        timeOver(chords, seed, [&](const Chord& c, Rng& rng) { return double(medium->transmittance(c.o, c.d, c.length, rng).g); });
        const Figures flight = timeOver(chords, seed + 1, [&](const Chord& c, Rng& rng) {
            Rgb beta(1);
            return sampleFreeFlight(*medium, c.o, c.d, c.length, rng, beta, [](float, float, Rgb) {}).collided ? 1.0 : 0.0;
        });
        const Figures ratio = timeOver(chords, seed + 2, [&](const Chord& c, Rng& rng) {
            return double(medium->transmittance(c.o, c.d, c.length, rng).g);
        });
        std::printf("%-16s %9.1f ns %10s %10.5f +- %8.5f %9.1f ns %10.5f +- %8.5f\n", medium->name().c_str(), flight.nsPerRay, "",
                    flight.mean, flight.standardError, ratio.nsPerRay, ratio.mean, ratio.standardError);
    }
    return 0;
}
