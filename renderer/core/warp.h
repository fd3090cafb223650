// Sampling routines: each maps uniform numbers in [0,1)^2 to a distribution, and
// each has its density beside it. tests/test_sampling.cpp checks every pair by chi-square.
#pragma once
#include <algorithm>
#include <cmath>
#include "core/vector.h"

namespace spbpm {

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 1.0f / kPi;

/// Concentric map of the square onto the unit disk (Shirley and Chiu 1997).
inline Vec2 sampleUniformDisk(Vec2 u) {
    float a = 2 * u.x - 1, b = 2 * u.y - 1;
    if (a == 0 && b == 0) return {0, 0};
    float r, phi;
    if (std::abs(a) > std::abs(b)) { r = a; phi = (kPi / 4) * (b / a); }
    else { r = b; phi = (kPi / 2) - (kPi / 4) * (a / b); }
    return {r * std::cos(phi), r * std::sin(phi)};
}

/// Cosine-weighted hemisphere around +z: pdf = cos(theta) / pi.
inline Vec3 sampleCosineHemisphere(Vec2 u) {
    Vec2 d = sampleUniformDisk(u);
    float z = std::sqrt(std::max(0.0f, 1 - d.x * d.x - d.y * d.y));
    return {d.x, d.y, z};
}
inline float cosineHemispherePdf(float cosTheta) { return cosTheta > 0 ? cosTheta * kInvPi : 0; }

/// A choice between two: true (the first) with probability p, and u rescaled in
/// place to a fresh uniform number in [0, 1) for the chosen one's own choices.
inline bool chooseFirst(float p, float& u) {
    const bool first = u < p;
    u = std::min(first ? u / p : (u - p) / (1 - p), 0x1.fffffep-1f);
    return first;
}

/// Uniform on the unit sphere: pdf = 1 / (4 pi).
inline Vec3 sampleUniformSphere(Vec2 u) {
    float z = 1 - 2 * u.x;
    float r = std::sqrt(std::max(0.0f, 1 - z * z));
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline constexpr float uniformSpherePdf() { return 1 / (4 * kPi); }

/// Uniform in the cone of directions within theta_max of +z:
/// pdf = 1 / (2 pi (1 - cos theta_max)).
inline Vec3 sampleUniformCone(Vec2 u, float cosThetaMax) {
    float z = 1 - u.x * (1 - cosThetaMax);
    float r = std::sqrt(std::max(0.0f, 1 - z * z));
    float phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}
inline float uniformConePdf(float cosThetaMax) { return 1 / (2 * kPi * (1 - cosThetaMax)); }

/// Uniform on a triangle, as barycentrics (b0, b1) of its first two vertices
/// (Heitz 2019's low-distortion map); pdf = 1 / area.
inline Vec2 sampleUniformTriangle(Vec2 u) {
    float b0, b1;
    if (u.x < u.y) {
        b0 = u.x / 2;
        b1 = u.y - b0;
    } else {
        b1 = u.y / 2;
        b0 = u.x - b1;
    }
    return {b0, b1};
}

/// Power heuristic with beta = 2 (Veach 1997) for two sampling techniques.
inline float powerHeuristic(float pdfA, float pdfB) {
    float a = pdfA * pdfA, b = pdfB * pdfB;
    if (std::isinf(a)) return 1;
    return a + b > 0 ? a / (a + b) : 0;
}

}  // namespace spbpm
