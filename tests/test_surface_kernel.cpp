// The surface kernel: the area of a disk cut by a polygon, exact against a fine
// grid; the kernel's support at walls, partitions, solids, corners and free
// edges; and the invariant the estimator rests on, tested through the map's own
// deposit test: the kernel's area is the area of exactly where forward rays
// deposit into it.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include "core/random.h"
#include "core/warp.h"
#include "geometry/convex_polygon.h"
#include "integrators/render_settings.h"
#include "integrators/spbpm/surface_kernel.h"
#include "integrators/spbpm/surface_photon_map.h"
#include "scene/scene.h"

using namespace spbpm;

namespace {

/// The area of a disk of radius r cut by a straight line at distance d from its centre.
double truncatedDisk(double r, double d) {
    return r * r * (M_PI - std::acos(d / r)) + d * std::sqrt(r * r - d * d);
}

/// The area of {x in the disk of radius r : inside(x)} on a 4000^2 midpoint grid:
/// exact to about the perimeter times a cell, 1e-3 r^2.
double gridArea(double r, const std::function<bool(double, double)>& inside) {
    const int n = 4000;
    const double cell = 2 * r / n;
    long count = 0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            double x = -r + (i + 0.5) * cell, y = -r + (j + 0.5) * cell;
            count += x * x + y * y < r * r && inside(x, y);
        }
    return double(count) * cell * cell;
}

// A floor (z = 0, [-4, 4]^2, front +z); a partition through it at x = 1 (y and z
// in [-1, 1]); a wall at y = -1 (x in [0, 2], z in [-1, 1]) meeting it in a
// corner; a cube standing on the floor over [-3, -1] x [-1, 1] x [0, 2]; a sphere
// of radius 1 around (0, 0, 10), and one of radius 0.5 around (0, 0, 20).
const char* kScene = R"(
camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}
shapes:
  - {type: rectangle, transform: [{scale: 4}]}
  - {type: rectangle, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}
  - {type: rectangle, transform: [{translate: [1, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: 90}}]}
  - {type: cube, transform: [{translate: [-2, 0, 1]}]}
  - {type: sphere, center: [0, 0, 10], radius: 1}
  - {type: sphere, center: [0, 0, 20], radius: 0.5}
)";

const Vec3 kUp{0, 0, 1};
constexpr float kR = 0.2f;

/// The kernel at p on the scene's first shape (the floor) or another.
SurfaceKernel kernelAt(const Scene& scene, Vec3 p, Vec3 n = kUp, bool clip = true, int shape = 0) {
    std::vector<NearbyPrimitive> nearby;
    return surfaceKernel(*scene.geometry, scene.shapes[shape], p, n, kR * kR, clip, nearby);
}

/// Where the map deposits: hits drawn uniformly over the square of side 2 r about
/// p in the plane z = p.z, kept where onSurface says there is surface, each of
/// flux 1 / density. The photon's flux is then an unbiased estimate of the area
/// of the support.
/// The flux the map deposits into a photon with the kernel at p on `shape`
/// from `hits`.
double deposited(const Scene& scene, Vec3 p, int shape, const std::vector<ForwardHit>& hits) {
    BackwardPhoton ph;
    ph.p = p;
    ph.ng = ph.ns = kUp;
    ph.beta = ph.f = Rgb(1);
    ph.radius2 = kR * kR;
    ph.segments = 1;
    ph.kernel = kernelAt(scene, p, kUp, true, shape);
    SurfacePhotonMap map;
    map.build({ph});
    RayCounts counts;
    map.deposit(hits, 64, counts);
    return map.flux(0, LightComponent::Indirect).r;
}

double depositedArea(const Scene& scene, Vec3 p, const std::function<bool(float, float)>& onSurface) {
    Rng rng(7, 8);
    const int n = 400000;
    const float density = float(n) / (4 * kR * kR);
    std::vector<ForwardHit> hits;
    for (int i = 0; i < n; ++i) {
        Vec3 q{p.x + kR * (2 * rng.uniform() - 1), p.y + kR * (2 * rng.uniform() - 1), p.z};
        if (onSurface(q.x, q.y)) hits.push_back(ForwardHit{q, kUp, kUp, Rgb(1 / density), 2});
    }
    return deposited(scene, p, 0, hits);
}

bool onFloor(float x, float y) { return std::abs(x) <= 4 && std::abs(y) <= 4; }

}  // namespace

TEST_CASE("disk and polygon: the area they share is exact", "[kernel]") {
    const double r = 1;
    auto area = [&](std::vector<Vec2> corners) { return diskPolygonArea(corners, r); };
    // a square inside the disk, the disk inside a square, either winding
    CHECK(area({{-0.5f, -0.5f}, {0.5f, -0.5f}, {0.5f, 0.5f}, {-0.5f, 0.5f}}) == Approx(1.0).epsilon(1e-12));
    CHECK(area({{-2, -2}, {-2, 2}, {2, 2}, {2, -2}}) == Approx(M_PI).epsilon(1e-12));
    CHECK(area({{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) == Approx(M_PI).epsilon(1e-12));  // tangent edges
    // a half-plane at 0.3 from the centre, a polygon apart from the disk
    CHECK(area({{-2, -2}, {0.3f, -2}, {0.3f, 2}, {-2, 2}}) == Approx(truncatedDisk(r, 0.3)).epsilon(1e-6));
    CHECK(area({{2, 2}, {3, 2}, {3, 3}}) == 0);
    // triangles crossing the circle in every way, against the grid
    Rng rng(1, 2);
    for (int k = 0; k < 20; ++k) {
        Vec2 a{3 * rng.uniform() - 1.5f, 3 * rng.uniform() - 1.5f}, b{3 * rng.uniform() - 1.5f, 3 * rng.uniform() - 1.5f},
            c{3 * rng.uniform() - 1.5f, 3 * rng.uniform() - 1.5f};
        auto side = [](Vec2 p, Vec2 q, double x, double y) { return (q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x); };
        double s = side(a, b, c.x, c.y) > 0 ? 1 : -1;
        double grid = gridArea(r, [&](double x, double y) {
            return s * side(a, b, x, y) >= 0 && s * side(b, c, x, y) >= 0 && s * side(c, a, x, y) >= 0;
        });
        INFO("triangle " << k);
        CHECK(area({a, b, c}) == Approx(grid).margin(2e-3));
    }
}

TEST_CASE("convex polygon: a cut keeps the side below the plane", "[kernel]") {
    ConvexPolygon square({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0});
    square.cut({1, 1, 0}, 1.5f);  // x + y <= 1.5: a pentagon
    CHECK(square.size() == 5);
    square.cut({1, 0, 0}, 0.25f);  // and x <= 0.25
    REQUIRE(square.size() == 4);
    for (int i = 0; i < square.size(); ++i) CHECK(square[i].x <= 0.25f);
    square.cut({-1, 0, 0}, -2);   // x >= 2: nothing
    CHECK(square.size() == 0);
}

TEST_CASE("surface kernel: pi r^2 in the open, cut exactly at walls, solids, corners and edges", "[kernel]") {
    auto scene = Scene::fromText(kScene, "/tmp/spbpm-tests/kernel.yaml");
    const double r = kR, disk = M_PI * r * r;
    // the open floor; the disk, whatever the setting, when not clipping
    SurfaceKernel open = kernelAt(*scene, {0, 2, 0});
    CHECK(open.area == Approx(disk).epsilon(1e-6));
    CHECK(open.edgeCount == 0);
    CHECK(kernelAt(*scene, {0.9f, 0, 0}, kUp, false).area == Approx(disk).epsilon(1e-6));
    // 0.1 from the partition (either side), from the cube's side on the floor,
    // on the cube's top 0.1 from its convex edge, 0.1 from the floor's free edge
    for (Vec3 p : {Vec3{0.9f, 0, 0}, Vec3{1.1f, 0, 0}, Vec3{-0.9f, 0, 0}, Vec3{-1.1f, 0, 2}, Vec3{0, 3.9f, 0}}) {
        INFO("at " << p.x << " " << p.y << " " << p.z);
        CHECK(kernelAt(*scene, p).area == Approx(truncatedDisk(r, 0.1)).epsilon(1e-4));
    }
    // a wall is one edge, whichever side the photon is on
    SurfaceKernel wall = kernelAt(*scene, {0.9f, 0, 0});
    REQUIRE(wall.edgeCount == 1);
    CHECK(wall.edges[0].m.x == Approx(1).epsilon(1e-5));
    CHECK(wall.edges[0].h == Approx(0.1).epsilon(1e-4));
    // in the corner of the partition and the wall at y = -1: 0.1 and 0.15 away
    double corner = gridArea(r, [](double x, double y) { return x < 0.1 && y > -0.15; });
    SurfaceKernel inCorner = kernelAt(*scene, {0.9f, -0.85f, 0});
    CHECK(inCorner.edgeCount == 2);
    CHECK(inCorner.area == Approx(corner).epsilon(2e-3));
    // on the sphere, inside it: its curvature does not cut the disk (the cap in
    // the ball is pi r^2)
    CHECK(kernelAt(*scene, {0, 0, 9}, kUp, true, 4).area == Approx(disk).epsilon(1e-5));
}

TEST_CASE("surface kernel: its area is the area where the map takes deposits", "[kernel][photonmap]") {
    auto scene = Scene::fromText(kScene, "/tmp/spbpm-tests/kernel.yaml");
    // 400000 hits over a square of area 4 r^2, a fraction q of them kept: the
    // relative standard error sqrt((1 - q) / (q n)) is under 0.15 % for q > 0.3.
    struct Case {
        const char* what;
        Vec3 p;
        std::function<bool(float, float)> onSurface;
    };
    const Case cases[] = {
        {"open floor", {0, 2, 0}, onFloor},
        {"beside the partition: the floor behind it is lit, but not this photon's", {0.9f, 0, 0}, onFloor},
        {"near the partition's end: its trace is a line, and the area follows", {0.9f, 0.95f, 0}, onFloor},
        {"in the corner", {0.9f, -0.85f, 0}, onFloor},
        {"beside the cube on the floor: the floor under it", {-0.9f, 0.5f, 0}, onFloor},
        {"at the floor's free edge", {0.5f, 3.9f, 0}, onFloor},
        {"on the cube's top, at its edge", {-1.1f, 0.3f, 2},
         [](float x, float y) { return x >= -3 && x <= -1 && std::abs(y) <= 1; }},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        double area = kernelAt(*scene, c.p).area, flux = depositedArea(*scene, c.p, c.onSurface);
        CHECK(flux == Approx(area).epsilon(0.005));
    }
    // On top of the sphere of radius 0.5, where r = 0.4 R: the slab, not the
    // ball, bounds the cap (pi 2 R 0.1 r, 0.8 of pi r^2). Hits uniform over the
    // whole sphere, 2 million of them, 2 % of them in the cap: the relative
    // standard error is 0.5 %.
    const Vec3 top{0, 0, 20.5f};
    const double cap = M_PI * 2 * 0.5 * 0.1 * kR;
    CHECK(kernelAt(*scene, top, kUp, true, 5).area == Approx(cap).epsilon(1e-5));
    Rng rng(9, 10);
    const int n = 2000000;
    const float sphereArea = float(4 * M_PI * 0.25);
    std::vector<ForwardHit> hits;
    for (int i = 0; i < n; ++i) {
        Vec3 w = sampleUniformSphere({rng.uniform(), rng.uniform()});
        if (w.z > 0.8f) hits.push_back(ForwardHit{Vec3{0, 0, 20} + w * 0.5f, w, w, Rgb(sphereArea / n), 2});
    }
    CHECK(deposited(*scene, top, 5, hits) == Approx(cap).epsilon(0.025));
}

TEST_CASE("surface kernel settings: kernel_edges replaces edge_probes", "[kernel][scene]") {
    auto text = [](std::string render) {
        return std::string("camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}\nrender: ") + render +
               "\nshapes:\n  - {type: rectangle}\n";
    };
    auto scene = Scene::fromText(text("{edge_probes: 2}"), "/tmp/spbpm-tests/old.yaml");
    CHECK_FALSE(RenderSettings::ofScene(*Scene::fromText(text("{kernel_edges: false}"), "/tmp/spbpm-tests/new.yaml")).spbpm.kernelEdges);
    CHECK_THROWS_WITH(RenderSettings::ofScene(*scene),
                      Catch::Contains("old.yaml:2") && Catch::Contains("edge_probes") && Catch::Contains("kernel_edges"));
}
