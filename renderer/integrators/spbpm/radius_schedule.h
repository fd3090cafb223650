// The progressive radius of probabilistic PPM (Knaus and Zwicker 2011):
//   r_i^2 = r_1^2 * prod_{k=1}^{i-1} (k + alpha) / (k + 1),
// which makes the average of iterations 1..n converge: the variance of each
// iteration grows only as its kernel shrinks, and both bias and variance of the
// average vanish. It depends on the global iteration index alone, so a resumed or
// split render follows the same sequence.
#pragma once
#include <math.h>
#include <cmath>
#include <cstdint>
#include <functional>

namespace spbpm {

/// r_i^2 / r_1^2 for 1-based iteration i, in closed form through the log-gamma
/// function: prod_{k=1}^{i-1} (k + alpha)/(k + 1) = Gamma(i + alpha) / (Gamma(1 + alpha) Gamma(i + 1)).
/// (lgamma_r: std::lgamma writes the global signgam, a data race between groups.)
inline double radiusSquaredFactor(int64_t i, double alpha) {
    auto n = double(i);
    int sign;
    return std::exp(::lgamma_r(n + alpha, &sign) - ::lgamma_r(1 + alpha, &sign) - ::lgamma_r(n + 1, &sign));
}

/// The error estimate's model of an iteration's bias (FilmAccumulator): beta *
/// r_i / r_1. A kernel estimate's bias is second order in r where the light is
/// smooth but first order at its discontinuities (shadow edges, a light's
/// rim), and the first-order model is the one that does not promise accuracy
/// the image lacks (docs/method.md has what it gives on each scene).
inline std::function<double(int64_t)> radiusBiasWeight(double alpha) {
    return [alpha](int64_t i) { return std::sqrt(radiusSquaredFactor(i + 1, alpha)); };
}

}  // namespace spbpm
