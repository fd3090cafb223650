// Phase functions: the angular distribution of light scattered in a medium.
// Directions follow the BSDF convention: wo points back along the arriving ray
// (towards the camera on a backward path), wi is the scattered direction, and
// cos(theta) = dot(-wo, wi) is measured from the direction of propagation.
// Henyey-Greenstein (1941), which is isotropic at g = 0:
//   p(cos theta) = (1 - g^2) / (4 pi (1 + g^2 - 2 g cos theta)^(3/2)),
// g > 0 scattering forward. p is normalized over the sphere and sampled exactly,
// so a sampled direction's weight p / pdf is 1.
#pragma once
#include <algorithm>
#include <optional>
#include "core/vector.h"

namespace spbpm {

class SceneNode;

class PhaseFunction {
public:
    PhaseFunction() = default;
    /// g in (-1, 1); 0 is isotropic.
    explicit PhaseFunction(float g) : g_(g) {}
    /// `{type: isotropic}` or `{type: hg, g: G}`; validates its own keys.
    static PhaseFunction create(const SceneNode& node);
    /// A medium's `phase` key, isotropic when absent.
    static PhaseFunction ofMedium(const SceneNode& medium);

    float g() const { return g_; }
    /// The largest value of p, forward (g > 0) or backward (g < 0):
    /// (1 - g^2) / (4 pi (1 - |g|)^3).
    float maxValue() const { return evalCos(g_ < 0 ? -1.0f : 1.0f); }
    float eval(Vec3 wo, Vec3 wi) const { return evalCos(-dot(wo, wi)); }
    /// The density of sampling wi, equal to eval (exact sampling).
    float pdf(Vec3 wo, Vec3 wi) const { return eval(wo, wi); }
    /// A direction wi distributed as p(wo, .), by inverting the CDF of cos theta.
    Vec3 sample(Vec3 wo, Vec2 u) const;
    /// p split at a clip q into the part below and the part above it, each weighted:
    ///   below min(p, q) + above (p - q)+      (below, above in [0, 1]).
    struct Split {
        float q, below, above;
        float of(float p) const { return below * std::min(p, q) + above * std::max(p - q, 0.0f); }
    };
    /// A direction with density split.of(p), or none with probability 1 - its
    /// integral: one sampled from p, kept with probability split.of(p) / p (uKeep
    /// uniform in [0, 1)).
    std::optional<Vec3> sampleSplit(Vec3 wo, const Split& split, Vec2 u, float uKeep) const;

private:
    float evalCos(float cosTheta) const;
    float g_ = 0;
};

}  // namespace spbpm
