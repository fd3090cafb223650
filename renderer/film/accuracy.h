// The accuracy metric of the scene format: relative RMS error of luminance,
//     sqrt( (1/P) sum_p (Yhat_p - Y_p)^2 / (Y_p^2 + eps^2) ),  eps = 0.01 mean_p(Y_p),
// with Y the exact (reference) image and Yhat the estimate.
#pragma once
#include "core/image.h"

namespace spbpm {

/// eps of the metric for a reference of mean luminance meanY.
constexpr double accuracyEpsilon(double meanY) { return 0.01 * meanY; }

/// One pixel's term (yhat - y)^2 / (y^2 + eps^2). An exact pixel contributes 0
/// even where y = eps = 0 (an all-black reference); a wrong one there is +inf.
constexpr double relativeSquaredError(double yhat, double y, double eps) {
    const double d = yhat - y;
    return d == 0 ? 0 : d * d / (y * y + eps * eps);
}

/// Mean Rec.709 luminance over the pixels, summed in double.
/// Throws std::invalid_argument for an image without pixels.
double meanLuminance(const FloatImage& image);

/// The metric above. Throws std::invalid_argument if the sizes differ or the
/// images have no pixels.
double relativeRmsError(const FloatImage& estimate, const FloatImage& reference);

}  // namespace spbpm
