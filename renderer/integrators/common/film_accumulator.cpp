#include "integrators/common/film_accumulator.h"
#include <algorithm>
#include <cmath>
#include "output/accuracy.h"

namespace spbpm {

FilmAccumulator::FilmAccumulator(int width, int height)
    : width_(width), height_(height), sum_(size_t(width) * height),
      bucketLuminance_(size_t(width) * height * kBuckets) {}

void FilmAccumulator::add(size_t pixel, int64_t iteration, Rgb value) {
    sum_[pixel].add(value);
    bucketLuminance_[pixel * kBuckets + size_t(iteration % kBuckets)] += luminance(value);
}

void FilmAccumulator::merge(const FilmAccumulator& other) {
    for (size_t i = 0; i < sum_.size(); ++i) sum_[i].add(other.sum_[i]);
    for (size_t i = 0; i < bucketLuminance_.size(); ++i) bucketLuminance_[i] += other.bucketLuminance_[i];
}

void FilmAccumulator::clear() {
    iterations_ = 0;
    std::fill(sum_.begin(), sum_.end(), RgbSum{});
    std::fill(bucketLuminance_.begin(), bucketLuminance_.end(), 0.0);
}

FloatImage FilmAccumulator::image() const {
    FloatImage img(width_, height_);
    double inv = iterations_ > 0 ? 1.0 / double(iterations_) : 0.0;
    for (size_t i = 0; i < sum_.size(); ++i) img.pixels[i] = sum_[i].scaled(inv);
    return img;
}

double FilmAccumulator::estimatedError() const {
    if (iterations_ < kBuckets) return INFINITY;
    // bucket b holds the iterations i with i % B == b: its count
    double count[kBuckets];
    for (int b = 0; b < kBuckets; ++b) count[b] = double((iterations_ - b + kBuckets - 1) / kBuckets);
    size_t pixels = sum_.size();
    std::vector<double> mean(pixels);
    double meanY = 0;
    for (size_t p = 0; p < pixels; ++p) {
        mean[p] = luminance(sum_[p].r, sum_[p].g, sum_[p].b) / double(iterations_);
        meanY += mean[p];
    }
    double eps = accuracyEpsilon(meanY / double(pixels));
    double total = 0;
    for (size_t p = 0; p < pixels; ++p) {
        double spread = 0;
        for (int b = 0; b < kBuckets; ++b) {
            double d = bucketLuminance_[p * kBuckets + b] / count[b] - mean[p];
            spread += d * d;
        }
        double variance = spread / (kBuckets * (kBuckets - 1));
        // the metric's term for a deviation of one standard error
        total += relativeSquaredError(mean[p] + std::sqrt(variance), mean[p], eps);
    }
    return std::sqrt(total / double(pixels));
}

}  // namespace spbpm
