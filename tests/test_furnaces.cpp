// Scenes with analytic answers, rendered by every integrator: every order of
// indirect light (closed emitting sphere) and direct light from the environment
// (convex sphere under a constant sky).
#include <catch2/catch.hpp>
#include "render_check.h"

using namespace spbpm;

namespace {

/// A closed diffuse sphere of reflectance rho emitting Le on its inside, seen from
/// its centre: L = Le + rho L everywhere, so L = Le / (1 - rho) exactly.
const char* kClosedSphere = R"(
camera: {fov: 60, look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0]}}
film: {width: 16, height: 16}
materials: {wall: {type: diffuse, reflectance: 0.5}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: wall, emission: 1, two_sided: true}
render: {max_depth: 1000}
)";

/// A diffuse sphere under a uniform sky L sees the sky over its whole hemisphere:
/// irradiance pi L, so its radiance is rho L at every point.
const char* kSphereUnderSky = R"(
camera: {fov: 30, look_at: {origin: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0]}}
film: {width: 16, height: 16}
materials: {grey: {type: diffuse, reflectance: 0.6}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: grey}
lights:
  - {type: constant, radiance: 1}
)";

/// The same inside a null-material box: no surface at all, so nothing may change.
const char* kSphereUnderSkyInNullBox = R"(
camera: {fov: 30, look_at: {origin: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0]}}
film: {width: 16, height: 16}
materials: {grey: {type: diffuse, reflectance: 0.6}, nothing: {type: null}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: grey}
  - {type: cube, transform: [{scale: 2}], material: nothing}
lights:
  - {type: constant, radiance: 1}
)";

std::unique_ptr<Scene> load(const char* text) { return Scene::fromText(text, "/tmp/spbpm-tests/furnace.yaml"); }

}  // namespace

TEST_CASE("closed emitting sphere: radiance is Le / (1 - rho) for every integrator", "[furnace]") {
    auto scene = load(kClosedSphere);
    for (const char* integrator : {"pt", "spbpm", "spbpm-mis"}) {
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.integrator = *kIntegratorNames.find(integrator);
        auto result = test::renderBlocks(*scene, s, 512, 16);
        INFO(integrator << ": mean " << result.whole.mean << " +- " << result.whole.standardError);
        CHECK(test::sigmas(result.whole, 2.0) < 4);
        CHECK(result.whole.standardError < 0.005 * 2.0);  // the check has power
    }
}

TEST_CASE("convex diffuse sphere under a constant sky: radiance is rho L", "[furnace]") {
    // the pixels well inside the sphere's silhouette (radius 1 at distance 5 spans 6 pixels of 8 at fov 30)
    auto inside = [](int x, int y) { return (x - 7.5) * (x - 7.5) + (y - 7.5) * (y - 7.5) < 4.0 * 4.0; };
    for (const char* text : {kSphereUnderSky, kSphereUnderSkyInNullBox}) {
        auto scene = load(text);
        for (const char* integrator : {"pt", "spbpm", "spbpm-mis"}) {
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = *kIntegratorNames.find(integrator);
            auto result = test::renderBlocks(*scene, s, 256, 16, inside);
            INFO(integrator << ": mean " << result.whole.mean << " +- " << result.whole.standardError);
            CHECK(test::sigmas(result.whole, 0.6) < 4);
            CHECK(result.whole.standardError < 0.005 * 0.6);
        }
    }
}
