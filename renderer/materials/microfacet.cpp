#include "materials/microfacet.h"
#include <algorithm>
#include <cmath>
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {
namespace {

constexpr double kInvSqrtPi = 0.56418958354775628695;
/// Mitsuba's floor on the roughness: below it a lobe is a delta in all but name.
constexpr float kMinAlpha = 1e-4f;

float tan2Theta(Vec3 v) { return std::max(0.0f, 1 - v.z * v.z) / (v.z * v.z); }

/// x with C(x) = 1 + erf(x) + tanTheta exp(-x^2) / sqrt(pi) = target, for x below
/// hi (where C rises): twice the unnormalized CDF of the Beckmann slope seen from
/// theta (Heitz and d'Eon 2014). Newton's steps, kept inside a bisection bracket,
/// until the bracket no longer shrinks in double precision.
double invertSlopeCdf(double target, double tanTheta, double hi) {
    auto C = [&](double x) { return 1 + std::erf(x) + tanTheta * std::exp(-x * x) * kInvSqrtPi; };
    double lo = -7, x = std::clamp(0.0, lo, hi);
    for (int i = 0; i < 100 && hi - lo > 1e-12; ++i) {
        const double c = C(x) - target;
        if (c > 0) hi = x;
        else lo = x;
        const double slope = 2 * kInvSqrtPi * std::exp(-x * x) * (1 - x * tanTheta);
        double next = x - c / slope;
        if (!(next > lo && next < hi)) next = (lo + hi) / 2;
        if (next == x) break;
        x = next;
    }
    return x;
}

}  // namespace

MicrofacetDistribution::MicrofacetDistribution(Type type, float alphaU, float alphaV)
    : type_(type), alphaU_(std::max(alphaU, kMinAlpha)), alphaV_(std::max(alphaV, kMinAlpha)) {}

float MicrofacetDistribution::D(Vec3 m) const {
    if (!(m.z > 0)) return 0;
    const float z2 = m.z * m.z, ax = m.x / alphaU_, ay = m.y / alphaV_, s = ax * ax + ay * ay;  // s = slope^2 z^2
    const float area = kPi * alphaU_ * alphaV_;
    if (type_ == Type::Beckmann) return std::exp(-s / z2) / (area * z2 * z2);
    const float k = s + z2;
    return 1 / (area * k * k);
}

float MicrofacetDistribution::lambda(Vec3 v) const {
    if (!(tan2Theta(v) > 0)) return 0;
    // alpha^2 tan^2 in v's azimuth: (alpha_u^2 v_x^2 + alpha_v^2 v_y^2) / v_z^2
    const double ax = double(alphaU_) * v.x, ay = double(alphaV_) * v.y, a2t2 = (ax * ax + ay * ay) / (double(v.z) * v.z);
    if (type_ == Type::GGX) return float(0.5 * (std::sqrt(1 + a2t2) - 1));
    const double a = 1 / std::sqrt(a2t2);
    return float(0.5 * (std::erf(a) - 1) + std::exp(-a * a) * kInvSqrtPi / (2 * a));
}

float MicrofacetDistribution::G1(Vec3 v, Vec3 m) const {
    if (!(dot(v, m) * v.z > 0)) return 0;
    return 1 / (1 + lambda(v));
}

float MicrofacetDistribution::pdfVisible(Vec3 wi, Vec3 m) const {
    if (!(wi.z > 0)) return 0;
    return G1(wi, m) * std::max(0.0f, dot(wi, m)) * D(m) / wi.z;
}

Vec2 MicrofacetDistribution::sampleVisibleSlope(float cosThetaI, Vec2 u) const {
    const double c = std::clamp(double(cosThetaI), 1e-7, 1.0), tanTheta = std::sqrt(std::max(0.0, 1 - c * c)) / c;
    const double hi = tanTheta > 0 ? std::min(1 / tanTheta, 7.0) : 7.0;
    const double total = 1 + std::erf(hi) + tanTheta * std::exp(-hi * hi) * kInvSqrtPi;
    const double x = invertSlopeCdf(double(u.x) * total, tanTheta, hi);
    const double y = invertSlopeCdf(2 * double(u.y), 0, 7);  // exp(-y^2) / sqrt(pi), independent of x
    return {float(x), float(y)};
}

Vec3 MicrofacetDistribution::sampleVisible(Vec3 wi, Vec2 u) const {
    // Both distributions are a unit-roughness one stretched by alpha: sample its
    // visible normals as seen from wi stretched back.
    const Vec3 stretched = normalize(Vec3{alphaU_ * wi.x, alphaV_ * wi.y, wi.z});
    if (type_ == Type::GGX) {  // Heitz 2018: a point on the projected hemisphere
        const float len2 = stretched.x * stretched.x + stretched.y * stretched.y;
        const Vec3 t1 = len2 > 0 ? Vec3{-stretched.y, stretched.x, 0} / std::sqrt(len2) : Vec3{1, 0, 0};
        const Vec3 t2 = cross(stretched, t1);
        const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
        const float p1 = r * std::cos(phi), s = 0.5f * (1 + stretched.z);
        const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
        const Vec3 n = t1 * p1 + t2 * p2 + stretched * std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2));
        return normalize(Vec3{alphaU_ * n.x, alphaV_ * n.y, std::max(1e-7f, n.z)});
    }
    // Beckmann: a slope seen from theta in the plane of wi, turned to its azimuth.
    const Vec2 slope = sampleVisibleSlope(stretched.z, u);
    const float len = std::hypot(stretched.x, stretched.y);
    const float cosPhi = len > 0 ? stretched.x / len : 1, sinPhi = len > 0 ? stretched.y / len : 0;
    const float sx = cosPhi * slope.x - sinPhi * slope.y, sy = sinPhi * slope.x + cosPhi * slope.y;
    return normalize(Vec3{-alphaU_ * sx, -alphaV_ * sy, 1});
}

// Reads `distribution` (beckmann, ggx), and `alpha` or `alpha_u` and `alpha_v`,
// the keys of the anisotropic rough materials' tables.
Roughness Roughness::read(const SceneNode& node) {
    const auto type = node.getEnum("distribution", MicrofacetDistribution::Type::Beckmann, MicrofacetDistribution::kTypeNames);
    const bool anisotropic = node.has("alpha_u") || node.has("alpha_v");
    if (anisotropic && node.has("alpha")) node.failAt("alpha", "give alpha, or alpha_u and alpha_v, not both");
    if (!anisotropic) {
        const RgbTexture alpha = readRgbTexture(node.optionalChild("alpha"), Rgb(0.1f), {0, 4});
        return {type, alpha, alpha};
    }
    if (!node.has("alpha_u") || !node.has("alpha_v"))
        node.failAt(node.has("alpha_u") ? "alpha_u" : "alpha_v", "give both alpha_u and alpha_v");
    return {type, readRgbTexture(node.optionalChild("alpha_u"), Rgb(0.1f), {0, 4}),
            readRgbTexture(node.optionalChild("alpha_v"), Rgb(0.1f), {0, 4})};
}

MicrofacetDistribution MicrofacetDistribution::read(const SceneNode& node) {
    const Type type = node.getEnum("distribution", Type::Beckmann, kTypeNames);
    return MicrofacetDistribution(type, float(node.getNumberIn("alpha", 0.1, 0, 4)));
}

}  // namespace spbpm
