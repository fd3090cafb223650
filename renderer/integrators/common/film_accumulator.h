// The running image: per pixel, the sum in double of every iteration's
// estimate, and the same sums split into independent buckets of iterations,
// from which the render estimates its own error without a reference.
//
// Each iteration i of a biased estimator (SPBPM) is modelled per pixel as
//     Y_i = Y + beta_p w_i + noise,
// with w_i a known weight that shrinks as the iteration's radius does
// ((r_i / r_1)^2: the first-order bias of a 2D density kernel). Each bucket then
// holds, besides sum Y_i, the sum w_i Y_i, so that beta_p can be fitted and the
// bias of the mean, beta_p * mean(w_i), estimated along with its variance.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>
#include "core/rgb.h"
#include "output/image.h"

namespace spbpm {

class FilmAccumulator {
public:
    static constexpr int kBuckets = 8;
    /// w_i of iteration i (0-based); empty for an unbiased estimator.
    using BiasWeight = std::function<double(int64_t iteration)>;

    FilmAccumulator(int width, int height, BiasWeight biasWeight = {});

    /// Adds iteration `iteration`'s estimate for one pixel (thread-safe across pixels).
    void add(size_t pixel, int64_t iteration, Rgb value);
    /// Completes the next n iterations, once every pixel of each was added.
    void completeIterations(int64_t n);
    /// Adds another film's pixel sums (the asynchronous method's private films);
    /// the iterations they hold are completed on this film by the caller.
    void merge(const FilmAccumulator& other);
    /// Back to no sums and no iterations.
    void clear();

    int64_t iterations() const { return iterations_; }
    /// The average over the iterations so far.
    FloatImage image() const;
    /// The spec's relative RMS error of luminance, estimated from the film
    /// alone: per pixel, the variance of the mean (from the spread of the bucket
    /// means) plus the squared bias (fitted beta, its own variance taken out).
    /// Infinite until every bucket has two iterations.
    double estimatedError() const;
    /// The estimated RMS error of each pixel's luminance (the EXR's error layer);
    /// infinite where it is not yet available.
    std::vector<float> errorImage() const;

private:
    struct Bucket {
        double y = 0, wy = 0;  // sum Y_i and sum w_i Y_i
    };
    struct BucketWeights {
        double n = 0, w = 0, w2 = 0;  // iterations, sum w_i, sum w_i^2
    };
    /// Per-pixel mean luminance, variance of the mean and squared bias.
    struct PixelError {
        double mean, variance, bias2;
    };
    double weightOf(int64_t iteration) const;
    bool errorAvailable() const;
    PixelError pixelError(size_t pixel) const;

    int width_, height_;
    int64_t iterations_ = 0;
    BiasWeight biasWeight_;
    std::vector<RgbSum> sum_;
    std::vector<Bucket> buckets_;  // [pixel * kBuckets + bucket]
    BucketWeights weights_[kBuckets];
};

}  // namespace spbpm
