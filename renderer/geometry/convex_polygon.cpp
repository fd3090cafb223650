#include "geometry/convex_polygon.h"
#include <cmath>

namespace spbpm {

void ConvexPolygon::cut(Vec3 normal, float offset) {
    if (count_ >= kMaxCorners) return;
    std::array<Vec3, kMaxCorners> kept;
    int n = 0;
    for (int i = 0; i < count_; ++i) {
        Vec3 a = corners_[i], b = corners_[(i + 1) % count_];
        float da = dot(a, normal) - offset, db = dot(b, normal) - offset;
        if (da <= 0) kept[n++] = a;
        if ((da <= 0) != (db <= 0)) kept[n++] = a + (b - a) * (da / (da - db));  // the edge crosses the plane
    }
    corners_ = kept;
    count_ = n;
}

namespace {

/// The signed area of the disk's part of triangle (origin, a, b): along a-b, a
/// piece inside the circle spans a triangle with the origin, a piece outside it
/// a sector of the angle it subtends.
double diskTriangleArea(double ax, double ay, double bx, double by, double radius) {
    const double dx = bx - ax, dy = by - ay, r2 = radius * radius;
    // |a + t d|^2 = r^2: A t^2 + 2 B t + C = 0
    const double A = dx * dx + dy * dy, B = ax * dx + ay * dy, C = ax * ax + ay * ay - r2;
    double ts[4] = {0, 0, 0, 1};
    int n = 1;
    const double disc = B * B - A * C;
    if (A > 0 && disc > 0) {
        const double root = std::sqrt(disc);
        for (double t : {(-B - root) / A, (-B + root) / A})
            if (t > 0 && t < 1) ts[n++] = t;
    }
    ts[n++] = 1;
    double area = 0;
    for (int i = 0; i + 1 < n; ++i) {
        const double px = ax + ts[i] * dx, py = ay + ts[i] * dy;
        const double qx = ax + ts[i + 1] * dx, qy = ay + ts[i + 1] * dy;
        const double mx = 0.5 * (px + qx), my = 0.5 * (py + qy);
        const double cross = px * qy - py * qx;
        if (mx * mx + my * my < r2) area += 0.5 * cross;  // a tangent edge is outside
        else area += 0.5 * r2 * std::atan2(cross, px * qx + py * qy);
    }
    return area;
}

}  // namespace

double diskPolygonArea(std::span<const Vec2> corners, double radius) {
    double area = 0;
    for (size_t i = 0; i < corners.size(); ++i) {
        const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
        area += diskTriangleArea(a.x, a.y, b.x, b.y, radius);
    }
    return std::abs(area);
}

}  // namespace spbpm
