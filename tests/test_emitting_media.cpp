// Media that emit light (media/volume_emission.h, lights/medium_light.h): the
// points their light sampling draws against the density it reports (chi-square),
// the blackbody table against Planck's law, a homogeneous glowing ball against
// its closed form, and the integrators against each other where light leaves
// an emitting medium, is scattered in it and lights walls. The closed rooms with
// emitting media are in test_exact_rooms.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "bench/glowing_ball.h"
#include "chi_square.h"
#include "core/blackbody.h"
#include "core/scene_error.h"
#include "core/scene_node.h"
#include "media/density_grid.h"
#include "render_check.h"
#include "temp_dir.h"

using namespace spbpm;
using Catch::Matchers::Contains;

namespace {

// The chi-square tests of this file, each at a level that keeps the file's
// chance of a false rejection at 1 %.
constexpr int kChi2Tests = 2;
const double kAlpha = chi2::sidakAlpha(0.01, kChi2Tests);

std::unique_ptr<Medium> mediumOf(const std::string& yaml) {
    return createMedium("m", SceneNode::parse(yaml, "/tmp/m.yaml").child("m"));
}

/// A density of 1 over voxels [0, 24)^3 (voxel size 1/16, so that the bricks'
/// faces are binary fractions) and an emission grid
/// `e` of two blobs of different brightness and a constant block, beside zeros.
void writeEmittingGrids(const std::string& path) {
    writeSparseDensityGrids(path, {{"density", [](const VoxelSetter& set) {
                                        for (int z = 0; z < 24; ++z)
                                            for (int y = 0; y < 24; ++y)
                                                for (int x = 0; x < 24; ++x) set({x, y, z}, 1.0f);
                                    }, 0.0625, Vec3(0)},
                                   {"e", [](const VoxelSetter& set) {
                                        for (int z = 0; z < 24; ++z)
                                            for (int y = 0; y < 24; ++y)
                                                for (int x = 0; x < 24; ++x) {
                                                    const float d1 = float((x - 5) * (x - 5) + (y - 6) * (y - 6) + (z - 5) * (z - 5));
                                                    const float d2 = float((x - 17) * (x - 17) + (y - 15) * (y - 15) + (z - 16) * (z - 16));
                                                    float v = std::max(0.0f, 1 - d1 / 20) * 3 + std::max(0.0f, 1 - d2 / 30);
                                                    if (x >= 16 && y < 8 && z >= 16) v = 0.5f;  // a constant block
                                                    if (v > 0) set({x, y, z}, v);
                                                }
                                    }, 0.0625, Vec3(0)}});
}

/// Pearson's test of points drawn (sample(rng) -> EmitterPoint) in bins of side
/// `width` from `lower`, against the density reported. lower and width are binary
/// fractions, and so are the faces of what is sampled, so that a bin's faces are
/// exactly where they fall and a point on a face is in the bin above it.
template <typename Sample, typename Pdf>
chi2::Result testPoints(Vec3 lower, float width, int bins, size_t n, Sample&& sample, Pdf&& pdf) {
    const Vec3 size = Vec3(width * float(bins));
    auto binOf = [&](Vec3 p) -> int {
        int index[3];
        for (int a = 0; a < 3; ++a) {
            const double i = std::floor((double(p[a]) - double(lower[a])) / double(width));
            if (!(i >= 0 && i < bins)) return -1;
            index[a] = int(i);
        }
        return index[0] + bins * (index[1] + bins * index[2]);
    };
    const size_t cells = size_t(bins * bins * bins);
    std::vector<double> observed(cells + 1, 0), expected(cells + 1, 0);
    Rng rng(3, 1);
    // A point drawn with density 0 would be declined, as light sampling declines it:
    // it counts with those outside.
    for (size_t k = 0; k < n; ++k) {
        const EmitterPoint x = sample(rng);
        const int b = x.pdf > 0 ? binOf(x.p) : -1;
        observed[b < 0 ? cells : size_t(b)] += 1;
    }
    // Each bin's mass by 6^3 jittered points.
    const int sub = 6;
    const Vec3 cell = size / float(bins);
    double total = 0;
    for (int k = 0; k < bins; ++k)
        for (int j = 0; j < bins; ++j)
            for (int i = 0; i < bins; ++i) {
                double mass = 0;
                for (int c = 0; c < sub * sub * sub; ++c) {
                    const Vec3 f((float(c % sub) + rng.uniform()) / sub, (float(c / sub % sub) + rng.uniform()) / sub,
                                 (float(c / sub / sub) + rng.uniform()) / sub);
                    mass += double(pdf(lower + Vec3(cell.x * (float(i) + f.x), cell.y * (float(j) + f.y), cell.z * (float(k) + f.z))));
                }
                mass *= double(cell.x) * cell.y * cell.z / (sub * sub * sub);
                expected[size_t(i + bins * (j + bins * k))] = mass * double(n);
                total += mass;
            }
    expected[cells] = std::max(1e-3, (1 - total) * double(n));
    return chi2::pearson(observed, expected);
}

}  // namespace

TEST_CASE("emitting media: light sampling draws points with the density it reports", "[media][emission][sampling]") {
    test::TempDir dir;
    const std::string path = dir.file("emit.vdb");
    writeEmittingGrids(path);
    auto grid = mediumOf("m: {type: vdb, file: " + path + ", albedo: 0.5, emission_grid: e}\n");
    REQUIRE(grid->emits());
    const EmitterSampler& emitters = grid->emitters();
    REQUIRE_FALSE(emitters.empty());
    auto sample = [&](Rng& rng) { return emitters.sample({rng.uniform(), rng.uniform(), rng.uniform()}, rng.uniform()); };
    REQUIRE_CHI2(testPoints(Vec3(-0.125f), 0.125f, 14, 400000, sample, [&](Vec3 p) { return emitters.pdf(p); }));
    // Every point that emits can be drawn; each drawn point reports the density pdf() gives it,
    // but where it rounds across a brick's face (some in a million points).
    Rng rng(5);
    int mismatched = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 p(1.7f * rng.uniform() - 0.1f, 1.7f * rng.uniform() - 0.1f, 1.7f * rng.uniform() - 0.1f);
        if (!grid->at(p).emission.isBlack()) REQUIRE(emitters.pdf(p) > 0);
        const EmitterPoint x = emitters.sample({rng.uniform(), rng.uniform(), rng.uniform()}, rng.uniform());
        REQUIRE(x.pdf > 0);
        mismatched += x.pdf == Approx(emitters.pdf(x.p)) ? 0 : 1;
    }
    CHECK(mismatched <= 2);

    SECTION("over boxes (a homogeneous medium's boundary shapes), overlaps adding") {
        EmitterSampler boxes = EmitterSampler::ofBoxes({{Vec3(0, 0, 0), Vec3(1, 0.5f, 0.5f)}, {Vec3(0.5f, 0.25f, 0), Vec3(1, 1, 1)}});
        auto drawn = [&](Rng& r) { return boxes.sample({r.uniform(), r.uniform(), r.uniform()}, r.uniform()); };
        REQUIRE_CHI2(testPoints(Vec3(-0.125f), 0.125f, 10, 300000, drawn, [&](Vec3 p) { return boxes.pdf(p); }));
    }
}

TEST_CASE("emitting media: a temperature grid glows at Planck's blackbody radiance", "[media][emission]") {
    test::TempDir dir;
    const std::string path = dir.file("hot.vdb");
    // Voxel x holds 100 x: 0 to 3100 units, at temperature_scale 1.5 and offset -300 K.
    writeSparseDensityGrids(path, {{"density", [](const VoxelSetter& set) {
                                        for (int x = 0; x < 32; ++x) set({x, 0, 0}, 1.0f);
                                    }, 1.0, Vec3(0)},
                                   {"t", [](const VoxelSetter& set) {
                                        for (int x = 0; x < 32; ++x) set({x, 0, 0}, 100.0f * float(x));
                                    }, 1.0, Vec3(0)}});
    auto m = mediumOf("m: {type: vdb, file: " + path + ", sigma_t: 2, albedo: 0.25, temperature_grid: t, temperature_scale: 1.5,"
                      " temperature_offset: -300, emission_scale: 0.5}\n");
    for (int x = 0; x < 32; ++x) {
        const double kelvin = 1.5 * 100 * x - 300;
        const Rgb e = m->at(Vec3(float(x), 0, 0)).emission;  // sigma_a = 2 (1 - 0.25) = 1.5
        INFO("voxel " << x << ": " << kelvin << " K");
        if (kelvin <= 0) {
            CHECK(e.isBlack());
            continue;
        }
        const Vec3 b = blackbodyRgb(kelvin);
        const double expected = luminance(double(b.x), double(b.y), double(b.z)) * 0.5 * 1.5;
        if (kelvin >= 800) CHECK(double(luminance(e)) == Approx(expected).epsilon(1e-4));
        else CHECK(double(luminance(e)) == Approx(expected).epsilon(0.05).margin(1e-9 * 0.75));
    }
}

TEST_CASE("emitting media: a positive temperature offset glows only within the temperature grid's bricks", "[media][emission]") {
    // 0 K plus 500 K glows: where the density reaches beyond the temperature grid,
    // the light stops at the grid's bricks, so that light sampling covers it all.
    test::TempDir dir;
    const std::string path = dir.file("warm.vdb");
    writeSparseDensityGrids(path, {{"density", [](const VoxelSetter& set) {
                                        for (int z = 0; z < 40; ++z)
                                            for (int y = 0; y < 8; ++y)
                                                for (int x = 0; x < 8; ++x) set({x, y, z}, 1.0f);
                                    }, 0.1, Vec3(0)},
                                   {"t", [](const VoxelSetter& set) { set({2, 2, 2}, 1000.0f); }, 0.1, Vec3(0)}});
    auto m = mediumOf("m: {type: vdb, file: " + path + ", albedo: 0.5, temperature_grid: t, temperature_offset: 500}\n");
    CHECK_FALSE(m->at(Vec3(0.1f, 0.1f, 0.1f)).emission.isBlack());  // 0 K + 500 inside the brick
    CHECK(m->at(Vec3(0.4f, 0.4f, 3.0f)).emission.isBlack());       // density, but no temperature brick
    Rng rng(9);
    for (int k = 0; k < 20000; ++k) {
        const Vec3 p(0.8f * rng.uniform(), 0.8f * rng.uniform(), 4 * rng.uniform());
        if (!m->at(p).emission.isBlack()) REQUIRE(m->emitters().pdf(p) > 0);
    }
}

TEST_CASE("emitting media: a vec3 emission grid glows in its own colours, times emission", "[media][emission][vdb]") {
    test::TempDir dir;
    const std::string path = dir.file("rgb.vdb");
    // Red at x < 6, blue at x >= 10, green in a block of its own; density everywhere.
    writeSparseDensityGrids(path, {{"density", [](const VoxelSetter& set) {
                                        for (int z = 0; z < 16; ++z)
                                            for (int y = 0; y < 16; ++y)
                                                for (int x = 0; x < 16; ++x) set({x, y, z}, 1.0f);
                                    }, 0.1, Vec3(0)},
                                   {"e", {}, 0.1, Vec3(0), [](const ColourVoxelSetter& set) {
                                        for (int z = 0; z < 16; ++z)
                                            for (int y = 0; y < 16; ++y)
                                                for (int x = 0; x < 16; ++x) {
                                                    if (x < 6) set({x, y, z}, Vec3(2, 0, 0));
                                                    else if (x >= 10) set({x, y, z}, Vec3(0, 0, 3));
                                                }
                                        set({8, 12, 12}, Vec3(0, 5, 0));
                                    }}});
    auto m = mediumOf("m: {type: vdb, file: " + path + ", sigma_t: 2, albedo: 0.5, emission_grid: e, emission: [1, 1, 0.5], emission_scale: 2}\n");
    // sigma_a = 1: emission = 2 * (1, 1, 0.5) * e.
    const Rgb red = m->at(Vec3(0.2f, 0.5f, 0.5f)).emission, blue = m->at(Vec3(1.2f, 0.5f, 0.5f)).emission;
    const Rgb green = m->at(Vec3(0.8f, 1.2f, 1.2f)).emission;
    CHECK(red.r == Approx(4));
    CHECK(red.g == 0);
    CHECK(blue.b == Approx(3));
    CHECK(blue.r == 0);
    CHECK(green.g == Approx(10));
    CHECK(m->at(Vec3(0.8f, 0.3f, 0.3f)).emission.isBlack());  // the gap between red and blue
    Rng rng(4);
    for (int k = 0; k < 20000; ++k) {
        const Vec3 p(1.7f * rng.uniform(), 1.7f * rng.uniform(), 1.7f * rng.uniform());
        if (!m->at(p).emission.isBlack()) REQUIRE(m->emitters().pdf(p) > 0);
    }
    // A vec3 grid where only a float one makes sense is an error at its key.
    try {
        mediumOf("m: {type: vdb, file: " + path + ", grid: e}\n");
        FAIL("no error");
    } catch (const SceneError& e) {
        CHECK_THAT(e.what(), Contains("file") && Contains("vec3s values, not float"));
    }
}

TEST_CASE("emitting media: a glowing ball matches its closed form, for every integrator", "[media][emission][exact]") {
    auto scene = Scene::fromText(glowing_ball::sceneText(32), "/tmp/ball.yaml");
    const int block = 16;
    const std::vector<double> exact = glowing_ball::exactBlocks(*scene, block);
    for (IntegratorType integrator : {IntegratorType::PathTracer, IntegratorType::Spbpm, IntegratorType::SpbpmMis}) {
        INFO(kIntegratorNames.name(integrator));
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.integrator = integrator;
        const test::BlockEstimates r = test::renderBlocks(*scene, s, 256, block);
        for (size_t b = 0; b < exact.size(); ++b) {
            INFO("block " << b << ": " << r.blocks[b].mean << " +- " << r.blocks[b].standardError << ", exact " << exact[b]);
            CHECK(test::sigmas(r.blocks[b], exact[b]) < 4);
            CHECK(r.blocks[b].standardError <= 0.005 * exact[b]);  // a 2 % bias is 4 standard errors
        }
    }
}

TEST_CASE("emitting media: the integrators agree on a scattering glow over a floor", "[media][emission][agreement]") {
    // The ball glows, scatters its own light (albedo 1/2) and lights a floor and a
    // wall: light sampled from the medium at the walls and inside it, forward rays
    // leaving it, and the paths' own gathering of its emission all take part.
    const std::string yaml =
        "camera: {fov: 40, look_at: {origin: [0, 1.5, 5], target: [0, 0.3, 0], up: [0, 1, 0]}}\n"
        "film: {width: 32, height: 32}\n"
        "materials: {nothing: {type: null}, white: {type: diffuse, reflectance: 0.7}}\n"
        "media: {glow: {type: homogeneous, sigma_a: 1, sigma_s: 1, emission: [1, 0.6, 0.3], phase: {type: hg, g: 0.3}}}\n"
        "shapes:\n"
        "  - {name: ball, type: sphere, material: nothing, interior: glow, transform: [{scale: 0.5}, {translate: [0, 0.7, 0]}]}\n"
        "  - {name: floor, type: rectangle, material: white, transform: [{rotate: {axis: [1, 0, 0], angle: -90}}, {scale: 3}]}\n"
        "  - {name: wall, type: rectangle, material: white, transform: [{scale: 3}, {translate: [0, 0, -1.5]}]}\n";
    auto scene = Scene::fromText(yaml, "/tmp/glow.yaml");
    test::checkIntegratorsAgree(*scene, 1024, 512, 16, 1.0, {IntegratorType::Spbpm, IntegratorType::SpbpmMis});
}

TEST_CASE("emitting media: the integrators agree on the fireball lighting a room", "[media][emission][agreement][vdb]") {
    auto scene = test::loadProjectScene("scenes/fireball/scene.yaml", 32);
    test::checkIntegratorsAgree(*scene, 1024, 512, 16, 32.0 / 256.0, {IntegratorType::Spbpm, IntegratorType::SpbpmMis});
}

TEST_CASE("emitting media: what cannot emit is an error naming its key", "[media][emission][errors]") {
    auto failsWith = [](const std::string& yaml, const std::string& what) {
        try {
            Scene::fromText(yaml, "/tmp/e.yaml");
            FAIL("no error");
        } catch (const SceneError& e) {
            CHECK_THAT(e.what(), Contains(what));
        }
    };
    const std::string camera = "camera: {fov: 30, look_at: {origin: [0, 0, 4], target: [0, 0, 0], up: [0, 1, 0]}}\n";
    const std::string ball = "shapes: [{name: ball, type: sphere, material: nothing, interior: glow}]\n"
                             "materials: {nothing: {type: null}}\n";
    failsWith(camera + ball + "media: {glow: {type: homogeneous, sigma_t: 1, emission: 1}}\n", "absorbs nothing");
    failsWith(camera + ball + "media: {glow: {type: homogeneous, sigma_a: 1, emission: 1, temperature: 1500}}\n",
              "give either emission or temperature");
    failsWith("camera: {fov: 30, medium: glow, look_at: {origin: [0, 0, 4], target: [0, 0, 0], up: [0, 1, 0]}}\n" + ball +
                  "media: {glow: {type: homogeneous, sigma_a: 1, emission: 1}}\n",
              "the camera's medium");
    failsWith(camera + "shapes: [{name: ball, type: sphere, material: nothing, exterior: glow}]\nmaterials: {nothing: {type: null}}\n"
                  "media: {glow: {type: homogeneous, sigma_a: 1, emission: 1}}\n",
              "the exterior of a shape");
    test::TempDir dir;
    const std::string path = dir.file("emit.vdb");
    writeEmittingGrids(path);
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", albedo: 0.5, emission_grid: flame}}\n",
              "emission_grid");
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", emission_grid: e}}\n", "absorbs nothing");
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", albedo: 0.5, emission_grid: e, temperature_grid: e}}\n",
              "give either emission_grid or temperature_grid");
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", albedo: 0.5, emission: 2}}\n",
              "emission: applies to emission_grid, which is not given");
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", albedo: 0.5, emission_grid: e, temperature_offset: 10}}\n",
              "temperature_offset: applies to temperature_grid, which is not given");
    failsWith(camera + ball + "media: {glow: {type: vdb, file: " + path + ", albedo: 0.5, emission_grid: e, emission_scale: 1e38, emission: 1e38}}\n",
              "the emitted radiance overflows");
    failsWith(camera + ball + "media: {glow: {type: homogeneous, sigma_a: 1e30, emission: 1e30}}\n", "the emission overflows");
}
