// Small fixed-size vectors for geometry. Float storage: Embree works in float,
// and every sum that must stay exact over a long render is kept in double elsewhere.
#pragma once
#include <algorithm>
#include <cmath>

namespace spbpm {

struct Vec2 {
    float x = 0, y = 0;
};

struct Vec3 {
    float x = 0, y = 0, z = 0;

    constexpr Vec3() = default;
    constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3(float v) : x(v), y(v), z(v) {}

    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vec3 operator+(Vec3 b) const { return {x + b.x, y + b.y, z + b.z}; }
    constexpr Vec3 operator-(Vec3 b) const { return {x - b.x, y - b.y, z - b.z}; }
    constexpr Vec3 operator-() const { return {-x, -y, -z}; }
    constexpr Vec3 operator*(float s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3 operator/(float s) const { return {x / s, y / s, z / s}; }
    Vec3& operator+=(Vec3 b) { x += b.x; y += b.y; z += b.z; return *this; }
    Vec3& operator-=(Vec3 b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
};

constexpr Vec3 operator*(float s, Vec3 v) { return v * s; }
constexpr float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3 v) { return std::sqrt(dot(v, v)); }
constexpr float lengthSquared(Vec3 v) { return dot(v, v); }
inline Vec3 normalize(Vec3 v) { return v / length(v); }
inline Vec3 abs(Vec3 v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
inline float maxComponent(Vec3 v) { return std::max(v.x, std::max(v.y, v.z)); }
inline Vec3 min(Vec3 a, Vec3 b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3 max(Vec3 a, Vec3 b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline bool isFinite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
/// The direction of v flipped, if needed, into the hemisphere around n.
constexpr Vec3 faceForward(Vec3 v, Vec3 n) { return dot(v, n) < 0 ? -v : v; }
/// Mirror reflection of w (pointing away from the surface) about n.
constexpr Vec3 reflect(Vec3 w, Vec3 n) { return 2 * dot(w, n) * n - w; }

/// Axis-aligned bounding box.
struct Bounds3 {
    Vec3 lower{INFINITY, INFINITY, INFINITY};
    Vec3 upper{-INFINITY, -INFINITY, -INFINITY};

    void extend(Vec3 p) { lower = min(lower, p); upper = max(upper, p); }
    void extend(const Bounds3& b) { lower = min(lower, b.lower); upper = max(upper, b.upper); }
    bool empty() const { return lower.x > upper.x; }
    Vec3 center() const { return (lower + upper) * 0.5f; }
    Vec3 diagonal() const { return upper - lower; }
    bool overlaps(const Bounds3& b) const {
        return lower.x <= b.upper.x && b.lower.x <= upper.x && lower.y <= b.upper.y && b.lower.y <= upper.y &&
               lower.z <= b.upper.z && b.lower.z <= upper.z;
    }
    bool contains(const Bounds3& b) const {
        return lower.x <= b.lower.x && b.upper.x <= upper.x && lower.y <= b.lower.y && b.upper.y <= upper.y &&
               lower.z <= b.lower.z && b.upper.z <= upper.z;
    }
    Bounds3 grown(float by) const { return {lower - Vec3(by), upper + Vec3(by)}; }
};

}  // namespace spbpm
