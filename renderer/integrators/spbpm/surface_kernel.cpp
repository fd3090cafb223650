#include "integrators/spbpm/surface_kernel.h"
#include <algorithm>
#include <cmath>
#include <optional>
#include <variant>
#include "core/frame.h"
#include "geometry/convex_polygon.h"

namespace spbpm {
namespace {

/// Walls are found where they cross this height above the surface, in radii:
/// within the slab, above the surface's own rounding.
constexpr float kWallHeight = 0.05f;

/// A triangle near the photon, in the photon's frame (origin at p, z along n).
struct LocalTriangle {
    Vec3 a, b, c;
    Vec3 u;  // its unit normal; |u.z| >= kSameSurfaceCos on the photon's own surface
};

LocalTriangle localTriangle(const Frame& frame, Vec3 p, const TriangleMesh& mesh, uint32_t triangle) {
    auto corner = [&](int k) { return frame.toLocal(mesh.positions[mesh.indices[3 * triangle + k]] - p); };
    LocalTriangle tri{corner(0), corner(1), corner(2), {}};
    tri.u = normalize(cross(tri.b - tri.a, tri.c - tri.a));
    return tri;
}

/// The distance from the origin to the segment a-b, in the plane z = const.
float segmentDistance(Vec3 a, Vec3 b) {
    Vec3 d = b - a;
    float len2 = d.x * d.x + d.y * d.y;
    float t = len2 > 0 ? std::clamp(-(a.x * d.x + a.y * d.y) / len2, 0.0f, 1.0f) : 0.0f;
    return std::hypot(a.x + t * d.x, a.y + t * d.y);
}

/// The trace of a steep triangle at height z0 as a line, when it crosses that
/// height within r of the photon: {m, h} in the photon's frame.
std::optional<KernelEdge> wallTrace(const LocalTriangle& tri, float z0, float r) {
    Vec3 ends[3];
    int n = 0;
    const Vec3 corners[3] = {tri.a, tri.b, tri.c};
    for (int i = 0; i < 3; ++i) {
        Vec3 u = corners[i], v = corners[(i + 1) % 3];
        if ((u.z - z0) * (v.z - z0) < 0) ends[n++] = u + (v - u) * ((z0 - u.z) / (v.z - u.z));
    }
    if (n != 2 || !(segmentDistance(ends[0], ends[1]) < r)) return std::nullopt;
    float dx = ends[1].x - ends[0].x, dy = ends[1].y - ends[0].y, len = std::hypot(dx, dy);
    if (!(len > 1e-6f * r)) return std::nullopt;
    Vec3 m{dy / len, -dx / len, 0};
    float h = ends[0].x * m.x + ends[0].y * m.y;
    if (h < 0) m = -m, h = -h;
    return KernelEdge{m, h};
}

/// Adds a wall unless the same line is there already (the two triangles of one
/// quad); beyond kMaxEdges, the nearest are kept.
void addEdge(SurfaceKernel& kernel, KernelEdge e, float r) {
    auto same = [&](const KernelEdge& k) { return dot(k.m, e.m) > 0.99999f && std::abs(k.h - e.h) < 1e-4f * r; };
    auto end = kernel.edges.begin() + kernel.edgeCount;
    if (std::any_of(kernel.edges.begin(), end, same)) return;
    if (kernel.edgeCount < SurfaceKernel::kMaxEdges) {
        kernel.edges[kernel.edgeCount++] = e;
        return;
    }
    auto farthest = std::max_element(kernel.edges.begin(), end, [](auto& x, auto& y) { return x.h < y.h; });
    if (e.h < farthest->h) *farthest = e;
}

/// The area of a triangle of the photon's own surface that lies in the support:
/// cut by the slab and the walls, met with the ball, whose section by the
/// triangle's plane is the disk of radius sqrt(r^2 - d^2) about the foot of the
/// photon (d its distance from the plane).
double ownTriangleArea(const LocalTriangle& tri, const SurfaceKernel& kernel, float r) {
    ConvexPolygon piece(tri.a, tri.b, tri.c);
    piece.cut({0, 0, 1}, kSlabHalfThickness * r);
    piece.cut({0, 0, -1}, kSlabHalfThickness * r);
    for (uint32_t k = 0; k < kernel.edgeCount; ++k) piece.cut(kernel.edges[k].m, kernel.edges[k].h);
    if (piece.size() < 3) return 0;
    const Vec3 u = tri.u;
    float d = dot(tri.a, u);
    double rho2 = double(r) * r - double(d) * d;
    if (!(rho2 > 0)) return 0;
    Frame plane(u);
    std::array<Vec2, ConvexPolygon::kMaxCorners> flat;
    for (int i = 0; i < piece.size(); ++i) {
        Vec3 q = plane.toLocal(piece[i] - u * d);
        flat[i] = {q.x, q.y};
    }
    return diskPolygonArea(std::span(flat.data(), size_t(piece.size())), std::sqrt(rho2));
}

}  // namespace

SurfaceKernel surfaceKernel(const Geometry& geometry, const Shape& shape, Vec3 p, Vec3 n, float radius2,
                            bool clipToEdges, std::vector<NearbyPrimitive>& nearby) {
    SurfaceKernel kernel;
    const float r = std::sqrt(radius2);
    kernel.area = float(M_PI) * radius2;
    if (!clipToEdges || !(r > 0)) return kernel;
    const Frame frame(n);
    geometry.primitivesNear(p, r, nearby);
    // The nearby triangles in the photon's frame, each once (scratch kept per thread).
    thread_local std::vector<LocalTriangle> triangles;
    triangles.clear();
    for (const NearbyPrimitive& near : nearby)
        if (const auto* mesh = std::get_if<TriangleMesh>(&near.shape->geometry))
            triangles.push_back(localTriangle(frame, p, *mesh, near.primitive));
    // First the walls: steep triangles crossing the wall height within r.
    for (const LocalTriangle& tri : triangles)
        if (std::abs(tri.u.z) < kSameSurfaceCos)
            if (auto e = wallTrace(tri, kWallHeight * r, r)) addEdge(kernel, *e, r);
    // Then the photon's own surface within the walls.
    double area = 0;
    if (const auto* sphere = std::get_if<Sphere>(&shape.geometry)) {
        // The sphere's points at chord distance d lie d^2 / 2R off the tangent
        // plane, and those within chord distance rho form a cap of area pi rho^2
        // (Archimedes): the ball and the slab keep rho^2 = min(r^2, 2 R 0.1 r).
        const float rho2 = std::min(radius2, 2 * sphere->radius * kSlabHalfThickness * r);
        area += diskAreaWithinLines(std::span<const KernelEdge>(kernel.edges.data(), kernel.edgeCount), std::sqrt(rho2));
    }
    for (const LocalTriangle& tri : triangles)
        if (std::abs(tri.u.z) >= kSameSurfaceCos) area += ownTriangleArea(tri, kernel, r);
    // Edges back to world space, for the deposits' test.
    for (uint32_t k = 0; k < kernel.edgeCount; ++k) kernel.edges[k].m = frame.toWorld(kernel.edges[k].m);
    // The photon's own triangle always holds some of the disk; the floor only
    // keeps a degenerate one (a sliver lost to rounding) from dividing by zero.
    kernel.area = float(std::max(area, 1e-3 * M_PI * radius2));
    return kernel;
}

}  // namespace spbpm
