// The running image: per pixel, the sum in double of every iteration's
// estimate, and the same sums split into independent buckets of iterations,
// from which the render estimates its own error without a reference.
//
// Each iteration i of a biased estimator (SPBPM) is modelled per pixel as
//     Y_i = Y + beta_p w_i + noise,
// with w_i a known weight that shrinks as the iteration's radius does
// (radiusBiasWeight: r_i / r_1). Each bucket then holds, besides sum Y_i, the
// sum w_i Y_i, so that beta_p can be fitted and the bias of the mean,
// beta_p * mean(w_i), estimated along with its variance.
//
// A film holds the iterations of one IterationSlice: i above is the global
// index (it sets w_i), the buckets take the slice's local index, so the K
// tasks' films of a split job, combined, again have K times the iterations in
// each bucket.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <vector>
#include "core/rgb.h"
#include "scene/iteration_slice.h"
#include "scene/light_component.h"
#include "core/image.h"

namespace spbpm {

class FilmAccumulator {
public:
    static constexpr int kBuckets = 8;
    /// The error estimate exists from this many iterations on (eight in every
    /// bucket: fewer leave the fitted bias too noisy to stop a render on).
    static constexpr int64_t kMinIterationsForError = 8 * kBuckets;
    /// w_i of global iteration i (0-based); empty for an unbiased estimator.
    using BiasWeight = std::function<double(int64_t iteration)>;

    FilmAccumulator(int width, int height, BiasWeight biasWeight = {}, IterationSlice slice = {});

    /// Adds global iteration `iteration`'s estimate for one pixel, split by
    /// light component (thread-safe across pixels).
    void add(size_t pixel, int64_t iteration, const ComponentRgb& value);
    /// Completes the slice's next n iterations, once every pixel of each was added.
    void completeIterations(int64_t n);
    /// Adds another film's pixel sums (the asynchronous method's private films);
    /// the iterations they hold are completed on this film by the caller.
    void merge(const FilmAccumulator& other);
    /// Adds the whole film of another task of a split job: its pixel sums, its
    /// iterations and their weights. The result is the film one render of every
    /// iteration of both would hold (up to the order of the sums); it is to be
    /// read, not rendered on.
    void combine(const FilmAccumulator& task);
    /// Back to no sums and no iterations.
    void clear();
    /// The whole state, for checkpoints: read() on a film of the same size and
    /// bias weight restores exactly what write() saved. read() throws
    /// std::runtime_error for a short stream or a film of another size.
    void write(std::ostream& out) const;
    void read(std::istream& in);

    /// The iterations held (of this slice, or of every combined task).
    int64_t iterations() const { return iterations_; }
    const IterationSlice& slice() const { return slice_; }
    /// The average over the iterations so far: the sum of the components.
    FloatImage image() const;
    /// The average of one light component (the EXR's layers).
    FloatImage componentImage(LightComponent component) const;
    /// The spec's relative RMS error of luminance, estimated from the film
    /// alone: per pixel, the variance of the mean (from the spread of the bucket
    /// means) plus the squared bias (from the fitted beta, its own variance taken
    /// out); the bias terms are summed over the image first, and the sum counts
    /// only as far as it exceeds its own standard error.
    /// Infinite before kMinIterationsForError iterations.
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
    /// Mean luminance, variance of the mean and squared bias of a pixel, and
    /// the squared bias again with each bucket left out.
    struct PixelError {
        double mean, variance, bias2, bias2WithoutBucket[kBuckets];
    };

    double weightOf(int64_t iteration) const;
    bool errorAvailable() const;
    PixelError pixelError(size_t pixel) const;
    static double significantBias2(double bias2, const double (&bias2WithoutBucket)[kBuckets]);

    uint64_t id_;  // tells films apart in weightOf's per-thread cache (an address may be reused)
    int width_, height_;
    int64_t iterations_ = 0;
    BiasWeight biasWeight_;
    IterationSlice slice_;
    std::vector<std::array<RgbSum, kLightComponents>> sum_;  // per pixel, per component
    std::vector<Bucket> buckets_;  // [pixel * kBuckets + bucket]
    BucketWeights weights_[kBuckets];
};

}  // namespace spbpm
