// The running image: per pixel, the sum in double of every iteration's
// estimate, and the same sums split into independent buckets of iterations,
// from which the render estimates its own error without a reference
// (error_estimate.h; film_state.h saves and restores the sums).
//
// Each iteration i of a biased estimator (SPBPM) is modelled per pixel as
//     Y_i = Y + beta_p w_i + noise,
// with w_i a known weight that shrinks as the iteration's radius does
// (the integrator's bias model: SPBPM's is r_i / r_1). Each bucket then holds,
// besides sum Y_i, the sum w_i Y_i, so that beta_p can be fitted and the bias
// of the mean, beta_p * mean(w_i), estimated along with its variance.
//
// A film holds the iterations of one IterationSlice: i above is the global
// index (it sets w_i), the buckets take the slice's local index, so the K
// tasks' films of a split job, combined, again have K times the iterations in
// each bucket.
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <vector>
#include "core/image.h"
#include "core/rgb.h"
#include "core/stratified_sequence.h"
#include "scene/iteration_slice.h"
#include "scene/light_component.h"

namespace spbpm {

/// What a film holds, as plain data: the sums its image is the mean of, and
/// the bucket sums its error estimate fits.
struct FilmSums {
    static constexpr int kBuckets = 8;
    static_assert(kBuckets == StratifiedSequence::kSequences, "each bucket its own stratified sequence");
    struct Bucket {
        double y = 0, wy = 0;  // sum Y_i and sum w_i Y_i
    };
    struct BucketWeights {
        double n = 0, w = 0, w2 = 0;  // iterations, sum w_i, sum w_i^2
    };

    int width = 0, height = 0;
    int64_t iterations = 0;
    std::vector<std::array<RgbSum, kLightComponents>> pixels;  // per pixel, per component
    std::vector<Bucket> buckets;                               // [pixel * kBuckets + bucket]
    std::array<BucketWeights, kBuckets> weights{};             // iteration i is in bucket i mod kBuckets

    FilmSums(int w, int h)
        : width(w), height(h), pixels(size_t(w) * h), buckets(size_t(w) * h * kBuckets) {}
    size_t pixelCount() const { return pixels.size(); }
    const Bucket* bucketsOf(size_t pixel) const { return &buckets[pixel * kBuckets]; }
};

class FilmAccumulator {
public:
    static constexpr int kBuckets = FilmSums::kBuckets;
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
    /// Replaces every sum (a checkpoint's, film_state.h); throws
    /// std::invalid_argument for sums of another size.
    void restore(FilmSums sums);

    const FilmSums& sums() const { return sums_; }
    /// The iterations held (of this slice, or of every combined task).
    int64_t iterations() const { return sums_.iterations; }
    const IterationSlice& slice() const { return slice_; }
    /// The average over the iterations so far: the sum of the components.
    FloatImage image() const;
    /// The average of one light component (the EXR's layers).
    FloatImage componentImage(LightComponent component) const;

private:
    double weightOf(int64_t iteration) const;

    uint64_t id_;  // tells films apart in weightOf's per-thread cache (an address may be reused)
    BiasWeight biasWeight_;
    IterationSlice slice_;
    FilmSums sums_;
};

}  // namespace spbpm
