#include "core/blackbody.h"
#include <algorithm>
#include <cmath>
#include "core/colour_matching.h"

namespace spbpm {
namespace {

constexpr double kSpeedOfLight = 2.99792458e+8, kPlanck = 6.62607004e-34, kBoltzmann = 1.38064852e-23;

/// 4-point Gauss-Legendre nodes and weights on [-1, 1]: exact for the product of
/// the tables (linear on each 5 nm interval) and a cubic, and Planck's law is
/// smooth on 5 nm, so each interval's integral is exact to about 1e-9.
constexpr double kNodes[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
constexpr double kWeights[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};

}  // namespace

double planckRadiance(double wavelength, double kelvin) {
    const double lambda = wavelength * 1e-9;  // metres
    const double c0 = 2 * kPlanck * kSpeedOfLight * kSpeedOfLight, c1 = kPlanck * kSpeedOfLight / kBoltzmann;
    return 1e-9 * c0 / (std::pow(lambda, 5) * std::expm1(c1 / (lambda * kelvin)));  // per nm, not per m
}

Vec3 blackbodyRgb(double kelvin) {
    double xyz[3] = {0, 0, 0};
    // Over each interval between the tables' samples
    for (double lo = kCieMinWavelength; lo < kCieMaxWavelength; lo += 5) {
        const double hi = lo + 5;
        for (int k = 0; k < 4; ++k) {
            const double w = 0.5 * (lo + hi) + 0.5 * (hi - lo) * kNodes[k];
            const double weight = 0.5 * (hi - lo) * kWeights[k] * planckRadiance(w, kelvin);
            const CieSample cie = cieAt(w);
            xyz[0] += cie.x * weight;
            xyz[1] += cie.y * weight;
            xyz[2] += cie.z * weight;
        }
    }
    for (double& c : xyz) c *= kCieYNormalization;
    const Vec3 rgb = xyzToLinearSrgb(xyz);
    return {std::max(rgb.x, 0.0f), std::max(rgb.y, 0.0f), std::max(rgb.z, 0.0f)};
}

}  // namespace spbpm
