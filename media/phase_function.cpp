#include "media/phase_function.h"
#include <cmath>
#include "core/frame.h"
#include "core/warp.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `isotropic` phase function: none.
// Keys of the `hg` phase function:
// | key | default | range   | meaning                                           |
// |-----|---------|---------|---------------------------------------------------|
// | g   | 0       | (-1, 1) | Henyey-Greenstein asymmetry; > 0 scatters forward |
PhaseFunction PhaseFunction::create(const SceneNode& node) {
    std::string type = node.getString("type");
    if (type == "isotropic") {
        node.finish();
        return PhaseFunction();
    }
    if (type != "hg") node.failAt("type", "unknown phase function type '" + type + "' (isotropic, hg)");
    double g = node.getNumber("g", 0);
    if (!(g > -1 && g < 1)) node.failAt("g", "must lie in (-1, 1)");
    node.finish();
    return PhaseFunction(float(g));
}

PhaseFunction PhaseFunction::ofMedium(const SceneNode& medium) {
    auto node = medium.optionalChild("phase");
    return node ? create(*node) : PhaseFunction();
}

float PhaseFunction::evalCos(float cosTheta) const {
    float denominator = 1 + g_ * g_ - 2 * g_ * cosTheta;
    return (1 - g_ * g_) / (4 * kPi * denominator * std::sqrt(std::max(denominator, 1e-30f)));
}

std::optional<Vec3> PhaseFunction::sampleSplit(Vec3 wo, const Split& split, Vec2 u, float uKeep) const {
    Vec3 wi = sample(wo, u);
    float p = pdf(wo, wi);
    if (!(uKeep * p < split.of(p))) return std::nullopt;
    return wi;
}

/// cos theta = (1 + g^2 - ((1 - g^2) / (1 - g + 2 g u))^2) / (2 g), the inverse of
/// the Henyey-Greenstein CDF; uniform in [-1, 1] as g tends to 0.
Vec3 PhaseFunction::sample(Vec3 wo, Vec2 u) const {
    float cosTheta;
    if (std::abs(g_) < 1e-3f) {
        cosTheta = 1 - 2 * u.x;
    } else {
        float s = (1 - g_ * g_) / (1 - g_ + 2 * g_ * u.x);
        cosTheta = (1 + g_ * g_ - s * s) / (2 * g_);
    }
    cosTheta = std::clamp(cosTheta, -1.0f, 1.0f);
    float sinTheta = std::sqrt(std::max(0.0f, 1 - cosTheta * cosTheta));
    float phi = 2 * kPi * u.y;
    return Frame(-wo).toWorld({sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta});
}

}  // namespace spbpm
