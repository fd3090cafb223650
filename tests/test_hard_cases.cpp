// Hard cases whose answer follows from physics, not from a stored picture:
// glass of index 1 is no glass at all, total internal reflection and a very
// dense glass stay finite, a one-pixel film works, and media from nearly empty
// to nearly opaque, with albedo 1 and strongly peaked phase functions, agree
// between the two independent integrators with no sample rejected.
#include <catch2/catch.hpp>
#include <cstdio>
#include "integrators/render_loop.h"
#include "render_check.h"
#include "temp_dir.h"

using namespace spbpm;

namespace {

constexpr const char* kCaustics = "scenes/cornell-caustics/scene.yaml";
constexpr const char* kFog = "scenes/fog-box/scene.yaml";

/// Renders with both integrators (SPBPM's radius scaled to a full-size render's
/// world radius, unless radiusScale says otherwise) and checks that their means
/// agree and that no sample was rejected.
void checkBothAgree(const Scene& scene, int ptIterations, int photonIterations, int blockSize, double radiusScale = 0,
                    test::Power power = {}) {
    const auto r = test::checkIntegratorsAgree(scene, ptIterations, photonIterations, blockSize,
                                               radiusScale > 0 ? radiusScale : scene.film.width / 256.0, power);
    CHECK(std::isfinite(r.pt.whole.mean));
    CHECK(std::isfinite(r.spbpm.whole.mean));
    for (const char* integrator : {"pt", "spbpm"}) {
        RenderSettings s = RenderSettings::ofScene(scene);
        s.integrator = *kIntegratorNames.find(integrator);
        s.iterations = 16;
        FilmAccumulator film = makeFilm(scene, s);
        CHECK(renderProgressively(scene, s, film).counts.rejectedSamples == 0);
    }
}

}  // namespace

TEST_CASE("hard cases: glass of index 1 renders as no glass at all", "[hard]") {
    // The sphere then bends nothing, but it is still a specular surface to the
    // estimators (shadow rays stop at it; SPBPM carries the light behind it as
    // caustics): only the sum must be the same.
    auto ior1 = test::loadProjectScene(kCaustics, 32, {{"ior: 1.5", "ior: 1.0"}});
    auto none = test::loadProjectScene(kCaustics, 32, {{"  - \\{name: glass-sphere[^\\n]*\\n", ""}});
    for (const char* integrator : {"pt", "spbpm"}) {
        INFO(integrator);
        RenderSettings s = RenderSettings::ofScene(*ior1);
        s.integrator = *kIntegratorNames.find(integrator);
        s.spbpm.initialRadiusPixels *= 32.0 / 256.0;
        const int iterations = s.integrator == IntegratorType::PathTracer ? 1200 : 400;
        test::checkEstimatesAgree(test::renderBlocks(*ior1, s, iterations, 16), test::renderBlocks(*none, s, iterations, 16),
                                  "ior 1", "no sphere");
    }
}

TEST_CASE("hard cases: total internal reflection and index-4 glass stay finite and agree", "[hard]") {
    checkBothAgree(*test::loadProjectScene(kCaustics, 32, {{"ior: 1.5", "ior: 4.0"}}), 1200, 400, 16);
}

TEST_CASE("hard cases: degenerate, needle and coincident triangles change nothing of the light", "[hard]") {
    // The mesh's triangles have no area, or sit exactly on top of each other, or
    // are a needle 1e-6 wide: placed in the box, they may block light (the
    // coincident pair is a real square) but must not make NaNs or crash.
    const std::string obj = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/degenerate.obj";
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32,
        {{"shapes:\n", "shapes:\n  - {name: degenerate, type: obj, file: " + obj +
                        ", material: white, transform: [{translate: [-0.5, -0.2, 0.3]}, {scale: 0.4}]}\n"}});
    REQUIRE(scene->shapes.size() == test::loadProjectScene("scenes/cornell-box/scene.yaml", 32)->shapes.size() + 1);
    checkBothAgree(*scene, 1200, 400, 16);
}

TEST_CASE("hard cases: grazing light and a grazing view", "[hard]") {
    // The light a thin strip just above the floor, facing along it; the camera
    // level with the floor, looking along it.
    auto scene = test::loadProjectScene(
        "scenes/cornell-box/scene.yaml", 32,
        {{"transform: \\[\\{translate: \\[0, 0.99, 0.01\\]\\}, \\{rotate: \\{axis: \\[1, 0, 0\\], angle: 90\\}\\}, \\{scale: \\[0.23, 0.19, 0.19\\]\\}\\]",
          "transform: [{translate: [-0.9, -0.985, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}, {scale: [0.5, 0.01, 1]}]"},
         {"origin: \\[0, 0, 3.9\\], target: \\[0, 0, 0\\]", "origin: [0, -0.97, 3.9], target: [0, -0.97, 0]"}});
    REQUIRE(scene->camera.position().y == Approx(-0.97f));
    for (const Shape& shape : scene->shapes)
        if (shape.isEmitter()) REQUIRE(shape.bounds().upper.y < -0.97f);
    // The floor seen edge-on and lit along it: little light reaches the lens,
    // and a 20 % bias fails (over the image; 32 % in a block).
    checkBothAgree(*scene, 1200, 400, 16, 0, test::Power{0.05, 0.08});
}

TEST_CASE("hard cases: a one-pixel film", "[hard]") {
    // In the exact rooms (tests/test_exact_rooms.cpp) the pixel is 2: its one
    // backward photon has a radius of metres (three footprints of a 70 degree
    // pixel), so its kernel is the wall cut by the walls around it, and its four
    // forward rays an iteration deposit often enough to bound the error.
    for (const char* room : {"box", "partition"}) {
        auto scene = test::loadProjectScene(std::string("tests/scenes/rooms/") + room + ".yaml", 1,
                                            {{"width: 32", "width: 1"}, {"height: 32", "height: 1"}});
        for (auto [integrator, iterations] : {std::pair{IntegratorType::PathTracer, 20000}, std::pair{IntegratorType::Spbpm, 20000}}) {
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = integrator;
            s.spbpm.method = ParallelMethod::Sync;
            auto result = test::renderBlocks(*scene, s, iterations, 1);
            INFO(room << ", " << kIntegratorNames.name(integrator) << ": " << result.whole.mean << " +- " << result.whole.standardError);
            CHECK(test::sigmas(result.whole, 2.0) < 4);
            CHECK(result.whole.standardError < 0.005 * 2.0);  // a 2 % bias fails
        }
    }
    // and the caustics box's pixel is finite, with no sample rejected
    checkBothAgree(*test::loadProjectScene(kCaustics, 256, {{"width: 256", "width: 1"}, {"height: 256", "height: 1"}}), 4000, 2000, 1,
                   0, test::Power{0.25, 0.25});
}

TEST_CASE("hard cases: a medium of extinction 1e-6 is no medium", "[hard][media]") {
    auto thin = test::loadProjectScene(kFog, 32, {{"sigma_t: \\[0.8, 0.8, 0.8\\]", "sigma_t: 1e-6"}});
    auto none = test::loadProjectScene(kFog, 32, {{"  - \\{name: fog-bounds[^\\n]*\\n", ""}, {"  medium: fog\\n", ""}});
    RenderSettings s = RenderSettings::ofScene(*thin);
    s.integrator = IntegratorType::PathTracer;
    test::checkEstimatesAgree(test::renderBlocks(*thin, s, 600, 16), test::renderBlocks(*none, s, 600, 16), "1e-6", "none");
}

TEST_CASE("hard cases: the camera inside the medium, with the light", "[hard][media]") {
    auto scene = test::loadProjectScene(kFog, 32, {{"origin: \\[0, 0, 3.9\\]", "origin: [0, 0, 0.9]"},
                                                   {"fov: 39.3077", "fov: 80\n  medium: fog"}});
    REQUIRE(scene->cameraMedium != nullptr);
    checkBothAgree(*scene, 600, 200, 16);
}

TEST_CASE("hard cases: dense, white and strongly peaked media agree between the integrators", "[hard][media]") {
    SECTION("extinction 30 per unit, albedo 0.999") {
        // A wall of white fog between the light and the camera: the image is
        // nearly black (1e-4), too dark for a relative bound.
        checkBothAgree(*test::loadProjectScene(kFog, 32, {{"sigma_t: \\[0.8, 0.8, 0.8\\]", "sigma_t: 30"}, {"albedo: 0.85", "albedo: 0.999"}}),
                       600, 200, 16, 0, test::Power{1, 1});
    }
    SECTION("albedo 1") {
        checkBothAgree(*test::loadProjectScene(kFog, 32, {{"albedo: 0.85", "albedo: 1.0"}}), 1100, 400, 16);
    }
    SECTION("back-peaked g = -0.99") {
        // Volume photons with a phase function peaked at 1000 times isotropic
        // are heavy-tailed: one block of one run read 3 times the path tracer's
        // at 0.05 +- 0.026. Only a gross error fails here (40 % over the image).
        checkBothAgree(*test::loadProjectScene(kFog, 32, {{"g: 0.3", "g: -0.99"}}), 600, 200, 16, 0, test::Power{0.1, 0.6});
    }
    SECTION("extinction 1e5 per unit: an opaque, black-bodied fog") {
        // The fog hides the room: the image is the fog's black face and a few
        // pixels of wall beside it, too dark for a relative bound; what this
        // checks is that both stay finite and agree within their noise.
        checkBothAgree(*test::loadProjectScene(kFog, 32, {{"sigma_t: \\[0.8, 0.8, 0.8\\]", "sigma_t: 1e5"}}), 200, 100, 16,
                       0, test::Power{1, 1});
    }
}

// With g = 0.99 the volume photons' estimate is heavy-tailed at small radii:
// at a full-size render's world radius (1/8 of a pixel here) 200 iterations
// gave 0.138 +- 0.008 against the path tracer's 0.159 +- 0.001, an error bar
// that the rare large deposits make too small; 3200 iterations give 0.1597
// and 0.1657 (seeds 1 and 7) against the path tracer's 0.1582 (2000): no bias,
// but a heavy tail that needs more iterations than a test can spend (24 s for
// 3 % there). At the film's own radius (3 pixels) the means agree (0.06 %
// apart at 64 x 64, 300 iterations).
TEST_CASE("hard cases: forward-peaked g = 0.99 with albedo 1 agrees between the integrators", "[hard][media]") {
    // The heavy tail limits its power to a 10 % bias over the image (16 % in a block).
    checkBothAgree(*test::loadProjectScene(kFog, 32, {{"albedo: 0.85", "albedo: 1.0"}, {"g: 0.3", "g: 0.99"}}), 600, 300, 16, 1.0,
                   test::Power{0.025, 0.04});
}

TEST_CASE("hard cases: strongly peaked media under a small light agree with the phase clip traced", "[hard][media]") {
    // The clip (docs/method.md, "The phase clip") bounds the weight of a beam at
    // 4 times isotropic; here all the lobe above it is traced (phase_clip_merge 0,
    // where the pilot would merge most of it): the heavy tail of the two cases
    // above is gone. Under this small light the path tracer is the noisy
    // side (1.1 % of the image at 1000 iterations for g = -0.99, 0.5 % for 0.99),
    // so the power is 2 % over the image and 3.5 % in a block; the furnace and
    // the exact rooms check the clip with the default power under broad light.
    for (const char* g : {"g: -0.99", "g: 0.99"}) {
        INFO(g);
        auto scene = test::loadProjectScene(kFog, 32, {{"albedo: 0.85", "albedo: 1.0"}, {"g: 0.3", g},
                                                       {"  max_depth: 64", "  max_depth: 64\n  phase_clip_merge: 0"}});
        REQUIRE(RenderSettings::ofScene(*scene).spbpm.phaseClipMerge == 0.0);
        checkBothAgree(*scene, 1000, 600, 16, 0, test::Power{0.02, 0.035});
    }
}

namespace {

/// The unit rectangle ([-1,1]^2 in z = 0, facing +z) as an OBJ of n x n
/// squares, two triangles each, wound as the rectangle faces.
std::string writeTessellatedRectangle(const test::TempDir& dir, int n) {
    const std::string path = dir.file("floor.obj");
    std::FILE* f = std::fopen(path.c_str(), "w");
    REQUIRE(f);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) std::fprintf(f, "v %.9g %.9g 0\n", -1 + 2.0 * i / n, -1 + 2.0 * j / n);
    auto vertex = [n](int i, int j) { return 1 + i + (n + 1) * j; };
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            std::fprintf(f, "f %d %d %d\n", vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
            std::fprintf(f, "f %d %d %d\n", vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
        }
    REQUIRE(std::fclose(f) == 0);
    return path;
}

}  // namespace

TEST_CASE("hard cases: a floor of a million triangles renders as the one rectangle", "[hard][slow]") {
    // 708^2 squares: 1,002,528 triangles a fifth of a pixel wide. Acne on the
    // tiny triangles, light through their shared edges, or SPBPM's kernel-area
    // probes taking their edges for the surface's would change the image.
    test::TempDir dir;
    const std::string obj = writeTessellatedRectangle(dir, 708);
    auto rectangle = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    auto mesh = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32,
                                       {{"name: floor,      type: rectangle,", "name: floor, type: obj, file: " + obj + ","}});
    REQUIRE(mesh->shapes.size() == rectangle->shapes.size());
    REQUIRE(mesh->shapes[0].name == "floor");
    REQUIRE(std::get<TriangleMesh>(mesh->shapes[0].geometry).triangleCount() == 2 * 708 * 708);
    CHECK(mesh->shapes[0].area() == Approx(rectangle->shapes[0].area()).epsilon(1e-5));
    for (const char* integrator : {"pt", "spbpm"}) {
        RenderSettings settings = RenderSettings::ofScene(*rectangle);
        settings.integrator = *kIntegratorNames.find(integrator);
        settings.spbpm.initialRadiusPixels *= 32.0 / 256.0;  // the full render's radius in world units
        const auto flat = test::renderBlocks(*rectangle, settings, 300, 8);
        settings.seed += 1;  // independent samples, so the errors add
        const auto meshed = test::renderBlocks(*mesh, settings, 300, 8);
        INFO(integrator << ": " << meshed.whole.mean << " +- " << meshed.whole.standardError << " against "
                        << flat.whole.mean << " +- " << flat.whole.standardError);
        CHECK(test::sigmas(meshed.whole, flat.whole) < 4);
        CHECK(meshed.whole.standardError < 0.01 * flat.whole.mean);  // the check has power
        for (size_t b = 0; b < flat.blocks.size(); ++b) {
            INFO("block " << b << ": " << meshed.blocks[b].mean << " against " << flat.blocks[b].mean);
            CHECK(test::sigmas(meshed.blocks[b], flat.blocks[b]) < 4);
        }
    }
}

TEST_CASE("hard cases: a 4096 x 4096 film renders the mean of a small one", "[hard][slow]") {
    // 16.8 million pixels: the film's sums, the pixel indices, the photon map's
    // slots and the forward-ray streams all at sizes a 256 x 256 test never
    // reaches. One iteration at 4096^2 has the samples of 256 at 256^2 (and
    // the same world radius), so its image mean has half the standard error
    // of 64 small iterations, estimated from their spread. SPBPM is kept to
    // short paths and few forward rays to bound the test's time and memory:
    // max_depth 3 is the shortest whose forward rays deposit (light, a bounce,
    // the photon's surface: two segments, and the camera path's one).
    for (const char* integrator : {"pt", "spbpm"}) {
        auto small = test::loadProjectScene("scenes/cornell-box/scene.yaml", 256);
        auto large = test::loadProjectScene("scenes/cornell-box/scene.yaml", 4096);
        RenderSettings s = RenderSettings::ofScene(*small);
        s.integrator = *kIntegratorNames.find(integrator);
        s.maxDepth = std::string(integrator) == "pt" ? 64 : 3;
        s.spbpm.forwardRaysPerPixel = 0.05;
        s.spbpm.photonBudget = 1 << 20;
        s.spbpm.initialRadiusPixels = 3.0 / 16;  // at 256^2: the world radius of 3 pixels at 4096^2
        const auto reference = test::renderBlocks(*small, s, 64, 256);
        s.spbpm.initialRadiusPixels = 3.0;
        s.iterations = 1;
        s.seed += 1;
        FilmAccumulator film = makeFilm(*large, s);
        const RenderStats stats = renderProgressively(*large, s, film);
        CHECK(stats.counts.rejectedSamples == 0);
        if (s.integrator == IntegratorType::Spbpm) CHECK(stats.counts.deposits > 100000);
        const FloatImage image = film.image();
        double sum = 0;
        bool finite = true;
        for (const Rgb& p : image.pixels) {
            finite &= p.isFinite();
            sum += luminance(p);
        }
        CHECK(finite);
        const test::Estimate big{sum / double(image.pixels.size()), reference.whole.standardError / 2};
        INFO(integrator << ": " << big.mean << " at 4096^2 against " << reference.whole.mean << " +- "
                        << reference.whole.standardError << " at 256^2");
        CHECK(test::sigmas(big, reference.whole) < 4);
    }
}
