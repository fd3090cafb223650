// A convex polygon cut by half-spaces, and the area where a polygon meets a
// disk: together, the exact area of a kernel's support on a surface that walls
// and edges cut (integrators/spbpm/surface_kernel.h).
#pragma once
#include <array>
#include <span>
#include "core/vector.h"

namespace spbpm {

class ConvexPolygon {
public:
    /// Each cut adds at most one corner: a triangle cut eight times fits.
    static constexpr int kMaxCorners = 12;

    ConvexPolygon(Vec3 a, Vec3 b, Vec3 c) : corners_{a, b, c}, count_(3) {}
    ConvexPolygon(Vec3 a, Vec3 b, Vec3 c, Vec3 d) : corners_{a, b, c, d}, count_(4) {}

    /// Keeps the part where dot(x, normal) <= offset (Sutherland-Hodgman). A cut
    /// past kMaxCorners - 1 corners leaves the polygon as it was.
    void cut(Vec3 normal, float offset);

    int size() const { return count_; }
    Vec3 operator[](int i) const { return corners_[i]; }

private:
    std::array<Vec3, kMaxCorners> corners_;
    int count_;
};

/// The area of the part of a simple polygon (corners in order, either winding)
/// that lies within `radius` of the origin. Exact up to rounding: the polygon is
/// a signed sum of triangles (origin, a, b), and each of those meets the disk in
/// triangles and circular sectors, split where its edge a-b crosses the circle.
double diskPolygonArea(std::span<const Vec2> corners, double radius);

/// The area of the disk of `radius` about the origin of the plane z = 0 that
/// lies on the side dot(x, m) < h of every line (each with m in that plane and
/// h): a square about the disk, cut by each line, met with the disk.
template <class Line>
double diskAreaWithinLines(std::span<const Line> lines, float radius) {
    const float s = 2 * radius;
    ConvexPolygon square({-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0});
    for (const Line& line : lines) square.cut(line.m, line.h);
    std::array<Vec2, ConvexPolygon::kMaxCorners> flat;
    for (int i = 0; i < square.size(); ++i) flat[i] = {square[i].x, square[i].y};
    return diskPolygonArea(std::span(flat.data(), size_t(square.size())), radius);
}

}  // namespace spbpm
