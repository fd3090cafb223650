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
#include "core/frame.h"
#include "core/warp.h"
#include "lights/area_light.h"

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

TEST_CASE("SPBPM and the path tracer agree with area lights whose radiance is a texture", "[agreement][lights]") {
    // the disk's radiance a checkerboard over its (r, phi) coordinates, the ball's the
    // grid image over its (phi, theta): forward rays leave each point with the
    // radiance there, as emitter sampling and the hits that see them find it
    auto scene = test::loadProjectScene(
        kScene, 32,
        {{"  - \\{type: (spot|point|directional)[^\\n]*\\n", ""},
         {"  - \\{name: (mirror|glass)-ball[^\\n]*\\n", ""},
         {"emission: 3,", "emission: {type: checkerboard, color0: 6, color1: 0.5, to_uv: [{scale: [2, 4, 1]}]},"},
         {"emission: \\[4, 3, 2\\]", "emission: {type: bitmap, filename: textures/grid.png, filter_type: nearest}"}});
    REQUIRE(scene->lights.size() == 3);
    for (const Shape& shape : scene->shapes) CHECK((!shape.isEmitter() || shape.emissionTexture));
    // the bright checks near the floor are SPBPM's noisiest blocks
    requireAgreement(*scene, IntegratorType::Spbpm, 1500);
}

TEST_CASE("area lights: a textured radiance is what emitter sampling and forward rays draw, point by point", "[lights]") {
    // A wall whose left check emits 4 and right 0.1 (Mitsuba's checkerboard over
    // its uv), before a floor. Against quadratures of Le at the hits of rays, the
    // texture looked up where rays meet the wall: the irradiance that emitter
    // sampling estimates under each check, and the flux that forward rays carry
    // from each half of the wall.
    auto scene = Scene::fromText(R"(
camera: {fov: 45, look_at: {origin: [0, 2.2, 2.8], target: [0, 0.2, 0], up: [0, 1, 0]}}
film: {width: 8, height: 8}
materials: {floor: {type: diffuse, reflectance: 0.8}, black: {type: diffuse, reflectance: 0}}
shapes:
  - {type: rectangle, material: floor, transform: [{translate: [0, 0, 0.5]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
  - {type: rectangle, material: black, transform: [{translate: [0, 1, -0.5]}], emission: {type: checkerboard, color0: 4, color1: 0.1}}
)",
                                 "/tmp/spbpm-tests/checked-wall.yaml");
    const Shape& wall = scene->shapes[1];
    REQUIRE(wall.light);
    const AreaLight& light = *wall.light;
    auto seenAlong = [&](Vec3 from, Vec3 w) {  // Le along the ray, 0 if it misses the wall
        const auto hit = scene->geometry->intersect(Ray{from, w});
        return hit && hit->shape == &wall ? double(light.Le(*hit, -w).g) : 0.0;
    };
    const Vec3 up(0, 1, 0);
    for (const Vec3 x : {Vec3(-0.5f, 1e-3f, 0), Vec3(0.5f, 1e-3f, 0)}) {
        INFO("floor point x " << x.x);
        Rng rng(3);
        const int n = 2000000;
        double sum = 0, sum2 = 0;
        for (int k = 0; k < n; ++k) {
            const auto ls = light.sampleLi(x, {rng.uniform(), rng.uniform()}, {rng.uniform(), 0.5f});
            const double e = ls ? double(ls->Li.g) * std::max(0.0f, dot(up, ls->wi)) / ls->pdf : 0;
            sum += e;
            sum2 += e * e;
        }
        const double mean = sum / n, error = std::sqrt((sum2 / n - mean * mean) / n);
        // E = pi E_cos[Le] over cosine-distributed directions, on a 1000^2 grid
        double quadrature = 0;
        const int grid = 1000;
        for (int i = 0; i < grid; ++i)
            for (int j = 0; j < grid; ++j)
                quadrature += seenAlong(x, Frame(up).toWorld(sampleCosineHemisphere({(i + 0.5f) / grid, (j + 0.5f) / grid})));
        quadrature *= kPi / (double(grid) * grid);
        INFO("emitter sampling " << mean << " +- " << error << ", quadrature " << quadrature);
        CHECK(std::abs(mean - quadrature) < 4 * error + 2e-3 * quadrature);
        CHECK(error < 2e-3 * quadrature);
    }
    // The flux from each quarter of the wall (one check each): pi times the integral of Le over it.
    auto quarter = [](Vec3 p) { return (p.x < 0 ? 0 : 1) + (p.y < 1 ? 0 : 2); };  // the wall is [-1, 1] x [0, 2] at z = -0.5
    Rng rng(4);
    const int n = 400000;
    double flux[4] = {0, 0, 0, 0}, quadrature[4] = {0, 0, 0, 0};
    for (int k = 0; k < n; ++k) {
        const auto e = light.sampleEmission({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, {rng.uniform(), 0.5f});
        if (e) flux[quarter(e->o)] += e->flux.g / double(n);
    }
    const int grid = 400;
    for (int i = 0; i < grid; ++i)
        for (int j = 0; j < grid; ++j) {
            const Vec3 p(-1 + 2 * (i + 0.5f) / grid, 2 * (j + 0.5f) / grid, 1);
            quadrature[quarter(p)] += seenAlong(p, Vec3(0, 0, -1)) * kPi * 4 / (double(grid) * grid);
        }
    for (int q = 0; q < 4; ++q) {
        INFO("forward rays' flux from quarter " << q << ": " << flux[q] << ", quadrature " << quadrature[q]);
        CHECK(flux[q] == Approx(quadrature[q]).epsilon(0.01));
    }
    CHECK(std::max(quadrature[0], quadrature[1]) > 10 * std::min(quadrature[0], quadrature[1]));  // a bright check and a dark
}

TEST_CASE("SPBPM-MIS and the path tracer agree with every light type", "[agreement][mis]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{name: (mirror|glass)-ball[^\\n]*\\n", ""}});
    requireAgreement(*scene, IntegratorType::SpbpmMis);
}

TEST_CASE("SPBPM-MIS and the path tracer agree through glass and mirrors with area lights and the sky", "[agreement][mis]") {
    auto scene = test::loadProjectScene(kScene, 32, {{"  - \\{type: (spot|point|directional)[^\\n]*\\n", ""}});
    requireAgreement(*scene, IntegratorType::SpbpmMis);
}
