#include "film/accuracy.h"

#include <cmath>
#include <stdexcept>

namespace spbpm {

namespace {

double luminanceOf(const Rgb& c) { return luminance(double(c.r), double(c.g), double(c.b)); }

}  // namespace

double meanLuminance(const FloatImage& image) {
    if (image.pixels.empty()) throw std::invalid_argument("meanLuminance: image has no pixels");
    double sum = 0;
    for (const Rgb& p : image.pixels) sum += luminanceOf(p);
    return sum / double(image.pixels.size());
}

double relativeRmsError(const FloatImage& estimate, const FloatImage& reference) {
    if (estimate.width != reference.width || estimate.height != reference.height ||
        estimate.pixels.size() != reference.pixels.size())
        throw std::invalid_argument("relativeRmsError: estimate is " +
                                    std::to_string(estimate.width) + "x" +
                                    std::to_string(estimate.height) + ", reference is " +
                                    std::to_string(reference.width) + "x" +
                                    std::to_string(reference.height));
    const double eps = accuracyEpsilon(meanLuminance(reference));
    double sum = 0;
    for (size_t i = 0; i < reference.pixels.size(); ++i)
        sum += relativeSquaredError(luminanceOf(estimate.pixels[i]),
                                    luminanceOf(reference.pixels[i]), eps);
    return std::sqrt(sum / double(reference.pixels.size()));
}

}  // namespace spbpm
