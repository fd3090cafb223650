// The running image: per pixel, the sum in double of every iteration's estimate,
// and the same sums split into independent buckets of iterations, whose spread
// estimates the variance of the image without a reference.
#pragma once
#include <cstdint>
#include <vector>
#include "core/rgb.h"
#include "output/image.h"

namespace spbpm {

class FilmAccumulator {
public:
    static constexpr int kBuckets = 8;

    FilmAccumulator(int width, int height);

    /// Adds iteration `iteration`'s estimate for one pixel (thread-safe across pixels).
    void add(size_t pixel, int64_t iteration, Rgb value);
    /// Completes the next n iterations, once every pixel of each was added.
    void completeIterations(int64_t n) { iterations_ += n; }
    /// Adds another film's pixel sums (the asynchronous method's private films);
    /// the iterations they hold are completed on this film by the caller.
    void merge(const FilmAccumulator& other);
    /// Back to no sums and no iterations.
    void clear();

    int64_t iterations() const { return iterations_; }
    /// The average over the iterations so far.
    FloatImage image() const;
    /// The spec's relative RMS error of luminance, estimated from the spread of
    /// the bucket means: the variance of the mean of B equal buckets is
    /// sum_b (m_b - m)^2 / (B (B - 1)). Measures variance only, not the bias of
    /// photon density estimation. Infinite until every bucket has an iteration.
    double estimatedError() const;

private:
    int width_, height_;
    int64_t iterations_ = 0;
    std::vector<RgbSum> sum_;
    std::vector<double> bucketLuminance_;  // [pixel * kBuckets + bucket]
};

}  // namespace spbpm
