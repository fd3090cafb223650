// The kernel's area on the surface, measured by probe rays: the exact truncated
// disk near a wall (concave edge) and near the side of a solid (convex edge),
// close to it where an open sheet ends (a free edge, placed by bisection), pi r^2 on an open plane and inside a sphere.
#include <catch2/catch.hpp>
#include <cmath>
#include "integrators/spbpm/kernel_area.h"
#include "scene/scene.h"

using namespace spbpm;

namespace {

/// The area of a disk of radius r cut by a straight line at distance d from its centre.
double truncatedDisk(double r, double d) {
    return r * r * (M_PI - std::acos(d / r)) + d * std::sqrt(r * r - d * d);
}

/// The mean estimate over many random rotations (the estimate is unbiased for A).
double meanArea(const Scene& scene, Vec3 p, Vec3 n, float r, int directions) {
    BackwardPhoton photon;
    photon.p = p;
    photon.ng = photon.ns = n;
    photon.radius2 = r * r;
    Rng rng(3, 4);
    uint64_t rays = 0;
    double sum = 0;
    const int trials = 20000;
    for (int i = 0; i < trials; ++i) sum += kernelArea(*scene.geometry, photon, directions, rng, rays);
    return sum / trials;
}

// A floor (z = 0 plane, front +z) crossed by a wall at x = 1 (front -x, y and z in
// [-1, 1]), and a unit
// cube standing on the floor far away; a sphere of radius 1 around (0, 0, 10).
const char* kScene = R"(
camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}
shapes:
  - {type: rectangle, transform: [{scale: 4}]}
  - {type: rectangle, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}
  - {type: cube, transform: [{translate: [-2, 0, 1]}]}
  - {type: sphere, center: [0, 0, 10], radius: 1}
)";

}  // namespace

TEST_CASE("kernel area: pi r^2 on an open plane, the truncated disk at edges", "[kernel]") {
    auto scene = Scene::fromText(kScene, "/tmp/spbpm-tests/kernel.yaml");
    const float r = 0.2f;
    for (int directions : {3, 8}) {
        INFO(directions << " directions");
        // open floor: every probe reaches r, exactly
        CHECK(meanArea(*scene, {0, 2, 0}, {0, 0, 1}, r, directions) == Approx(M_PI * r * r).epsilon(1e-5));
        // 0.1 from the wall (a concave edge)
        CHECK(meanArea(*scene, {0.9f, 0, 0}, {0, 0, 1}, r, directions) == Approx(truncatedDisk(r, 0.1)).epsilon(0.01));
        // on the cube's top face (z = 2), 0.1 from its side at x = -1 (a convex edge)
        CHECK(meanArea(*scene, {-1.1f, 0, 2}, {0, 0, 1}, r, directions) == Approx(truncatedDisk(r, 0.1)).epsilon(0.01));
        // 0.1 from the floor's free edge at y = 4 (bisection places the end to an
        // eighth of the reach in the directions that pass it: within 3 % of the area)
        CHECK(meanArea(*scene, {0, 3.9f, 0}, {0, 0, 1}, r, directions) == Approx(truncatedDisk(r, 0.1)).epsilon(0.03));
        // inside the sphere, seen from its centre: its own curvature does not cut the disk
        CHECK(meanArea(*scene, {0, 0, 9}, {0, 0, 1}, r, directions) == Approx(M_PI * r * r).epsilon(1e-5));
    }
    // no probes: pi r^2
    CHECK(meanArea(*scene, {0.9f, 0, 0}, {0, 0, 1}, r, 0) == Approx(M_PI * r * r));
}
