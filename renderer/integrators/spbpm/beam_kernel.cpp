#include "integrators/spbpm/beam_kernel.h"
#include <algorithm>
#include <optional>
#include <variant>
#include "core/frame.h"
#include "geometry/closest_point.h"
#include "geometry/convex_polygon.h"
#include "geometry/geometry.h"
#include "scene/scene.h"

namespace spbpm {
namespace {

/// A primitive's plane (beam_kernel.h), with what decides whether a nearer
/// plane already holds the whole primitive.
struct Candidate {
    KernelPlane plane;
    const NearbyPrimitive* primitive;
};

/// Whether beams go on through a surface at `point` (normal ng), crossing it
/// in `direction` from `medium`: a null surface with a medium beyond it, into
/// which they go on (and deposit into any volume photon). Every other surface
/// ends them.
bool beamsCross(const Scene& scene, const Shape& shape, Vec3 point, Vec3 ng, Vec3 direction, const Medium* medium) {
    if (!shape.isNullSurface) return false;
    SurfaceHit hit;
    hit.p = point;
    hit.ng = hit.ns = ng;
    hit.shape = &shape;
    hit.offsetScale = shape.offsetScale();
    return scene.mediumAcross(hit, direction, medium) != nullptr;
}

/// The plane of a triangle, or nothing where none is needed: one that beams
/// cross, or one farther than r.
std::optional<Candidate> trianglePlane(const Scene& scene, Vec3 p, const Medium* medium, float r,
                                       const NearbyPrimitive& near, const TriangleMesh& mesh) {
    const Vec3 a = mesh.corner(near.primitive, 0), b = mesh.corner(near.primitive, 1), c = mesh.corner(near.primitive, 2);
    const Vec3 q = closestPointOnTriangle(p, a, b, c);
    const Vec3 ng = normalize(cross(b - a, c - a));
    const float distance = length(q - p);
    if (!(distance < r)) return std::nullopt;
    // At distance 0 the photon lies on the triangle: either side is the plane.
    const Vec3 n = distance > 1e-6f * r ? (q - p) / distance : ng;
    if (beamsCross(scene, *near.shape, q, ng, n, medium)) return std::nullopt;
    return Candidate{{n, distance}, &near};
}

/// The plane of a sphere, seen from outside or inside (beam_kernel.h), or
/// nothing, as for a triangle.
std::optional<Candidate> spherePlane(const Scene& scene, Vec3 p, const Medium* medium, float r,
                                     const NearbyPrimitive& near, const Sphere& s) {
    const Vec3 toP = p - s.center;
    const float D = length(toP);
    const bool inside = D < s.radius;
    if (!(std::abs(D - s.radius) < r) || !(D > 0)) return std::nullopt;
    const Vec3 out = toP / D;
    if (beamsCross(scene, *near.shape, s.center + out * s.radius, out, inside ? out : -out, medium)) return std::nullopt;
    if (!inside) return Candidate{{-out, D - s.radius}, &near};
    const float h = (s.radius * s.radius - D * D - r * r) / (2 * D);
    return Candidate{{out, std::max(0.0f, h)}, &near};
}

/// Whether the primitive lies wholly beyond the plane (a triangle's corners do;
/// a sphere seen from outside, its nearest point).
bool liesBeyond(const NearbyPrimitive& near, Vec3 p, const KernelPlane& plane, float tolerance) {
    const float floor = plane.distance - tolerance;
    if (const auto* mesh = std::get_if<TriangleMesh>(&near.shape->geometry)) {
        for (int k = 0; k < 3; ++k)
            if (dot(mesh->corner(near.primitive, k) - p, plane.n) < floor) return false;
        return true;
    }
    const auto& s = std::get<Sphere>(near.shape->geometry);
    return length(s.center - p) > s.radius && dot(s.center - p, plane.n) - s.radius >= floor;
}

/// The circular segment beyond a chord at c r from the centre, over r^2 (0 for c >= 1).
float segmentArea(float c) {
    if (!(c < 1)) return 0;
    return std::acos(c) - c * std::sqrt(std::max(0.0f, 1 - c * c));
}

}  // namespace

KernelBoundary kernelBoundary(const Scene& scene, Vec3 p, const Medium* medium, float r,
                              std::vector<NearbyPrimitive>& nearby) {
    KernelBoundary boundary;
    scene.geometry->primitivesNear(p, r, nearby, true);
    thread_local std::vector<Candidate> candidates;
    candidates.clear();
    for (const NearbyPrimitive& near : nearby) {
        const auto* mesh = std::get_if<TriangleMesh>(&near.shape->geometry);
        const auto candidate = mesh ? trianglePlane(scene, p, medium, r, near, *mesh)
                                    : spherePlane(scene, p, medium, r, near, std::get<Sphere>(near.shape->geometry));
        if (candidate) candidates.push_back(*candidate);
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.plane.distance < y.plane.distance; });
    const float tolerance = 1e-4f * r;
    for (const Candidate& c : candidates) {
        const auto end = boundary.planes.begin() + boundary.count;
        if (std::any_of(boundary.planes.begin(), end, [&](const KernelPlane& kept) { return liesBeyond(*c.primitive, p, kept, tolerance); }))
            continue;
        if (boundary.count == KernelBoundary::kMaxPlanes) break;
        boundary.planes[boundary.count++] = c.plane;
    }
    return boundary;
}

float kernelInsideFraction(const KernelBoundary& boundary, float radius2, Vec3 w) {
    if (boundary.count == 0) return 1;
    // Each plane as two lines across the disk: -c' < dot(y, m) < c for y in the
    // disk's plane, m unit; a line cuts only where it comes within r.
    const float r = std::sqrt(radius2), floor = kMinHalfWidth * r;
    struct Line {
        Vec3 m;
        float h;
    };
    std::array<Line, 2 * KernelBoundary::kMaxPlanes> cuts;
    int n = 0;
    for (uint32_t i = 0; i < boundary.count; ++i) {
        const KernelPlane& plane = boundary.planes[i];
        const Vec3 across = plane.n - w * dot(plane.n, w);
        const float sine = length(across);
        const float c = plane.distance, cBelow = std::max(plane.distance, floor);
        // Nearly parallel to the disk, a plane cuts nothing (the chord would lie beyond r).
        if (c < r * sine) cuts[n++] = {across / sine, c / sine};
        if (cBelow < r * sine) cuts[n++] = {-across / sine, cBelow / sine};
    }
    if (n == 0) return 1;
    if (n <= 2 && (n == 1 || dot(cuts[0].m, cuts[1].m) < -0.999999f))  // chords of one plane: parallel
        return 1 - (segmentArea(cuts[0].h / r) + (n == 2 ? segmentArea(cuts[1].h / r) : 0)) / float(M_PI);
    // Several: the lines in the disk's own frame, met with it exactly.
    const Frame frame(w);
    for (int i = 0; i < n; ++i) cuts[i].m = frame.toLocal(cuts[i].m);
    const double area = diskAreaWithinLines(std::span<const Line>(cuts.data(), size_t(n)), r);
    return float(std::max(area / (M_PI * radius2), 1e-3));
}

}  // namespace spbpm
