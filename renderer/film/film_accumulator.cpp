#include "film/film_accumulator.h"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include "film/accuracy.h"

namespace spbpm {

namespace {

std::atomic<uint64_t> nextFilmId{1};

}  // namespace

FilmAccumulator::FilmAccumulator(int width, int height, BiasWeight biasWeight, IterationSlice slice)
    : id_(nextFilmId.fetch_add(1, std::memory_order_relaxed)), width_(width), height_(height),
      biasWeight_(std::move(biasWeight)), slice_(slice), sum_(size_t(width) * height),
      buckets_(size_t(width) * height * kBuckets) {}

/// w_i, computed once per thread and iteration: every pixel of an iteration has the same.
double FilmAccumulator::weightOf(int64_t iteration) const {
    if (!biasWeight_) return 0;
    thread_local uint64_t film = 0;
    thread_local int64_t cached = -1;
    thread_local double w = 0;
    if (film != id_ || cached != iteration) {
        film = id_;
        cached = iteration;
        w = biasWeight_(iteration);
    }
    return w;
}

void FilmAccumulator::add(size_t pixel, int64_t iteration, const ComponentRgb& value) {
    for (int c = 0; c < kLightComponents; ++c) sum_[pixel][size_t(c)].add(value.c[size_t(c)]);
    Bucket& b = buckets_[pixel * kBuckets + size_t(slice_.local(iteration) % kBuckets)];
    const double y = luminance(value.total());
    b.y += y;
    b.wy += weightOf(iteration) * y;
}

void FilmAccumulator::completeIterations(int64_t n) {
    for (int64_t i = iterations_; i < iterations_ + n; ++i) {
        BucketWeights& b = weights_[i % kBuckets];
        const double w = biasWeight_ ? biasWeight_(slice_.global(i)) : 0;
        b.n += 1;
        b.w += w;
        b.w2 += w * w;
    }
    iterations_ += n;
}

void FilmAccumulator::merge(const FilmAccumulator& other) {
    for (size_t i = 0; i < sum_.size(); ++i)
        for (int c = 0; c < kLightComponents; ++c) sum_[i][size_t(c)].add(other.sum_[i][size_t(c)]);
    for (size_t i = 0; i < buckets_.size(); ++i) {
        buckets_[i].y += other.buckets_[i].y;
        buckets_[i].wy += other.buckets_[i].wy;
    }
}

void FilmAccumulator::combine(const FilmAccumulator& task) {
    merge(task);
    for (int b = 0; b < kBuckets; ++b) {
        weights_[b].n += task.weights_[b].n;
        weights_[b].w += task.weights_[b].w;
        weights_[b].w2 += task.weights_[b].w2;
    }
    iterations_ += task.iterations_;
}

void FilmAccumulator::clear() {
    iterations_ = 0;
    std::fill(sum_.begin(), sum_.end(), std::array<RgbSum, kLightComponents>{});
    std::fill(buckets_.begin(), buckets_.end(), Bucket{});
    std::fill(std::begin(weights_), std::end(weights_), BucketWeights{});
}

namespace {

template <typename T>
void writeArray(std::ostream& out, const T* data, size_t count) {
    out.write(reinterpret_cast<const char*>(data), std::streamsize(sizeof(T) * count));
}

template <typename T>
void readArray(std::istream& in, T* data, size_t count) {
    if (!in.read(reinterpret_cast<char*>(data), std::streamsize(sizeof(T) * count)))
        throw std::runtime_error("the film's state is cut short");
}

}  // namespace

void FilmAccumulator::write(std::ostream& out) const {
    const int64_t header[3] = {width_, height_, iterations_};
    writeArray(out, header, 3);
    writeArray(out, weights_, kBuckets);
    writeArray(out, sum_.data(), sum_.size());
    writeArray(out, buckets_.data(), buckets_.size());
}

void FilmAccumulator::read(std::istream& in) {
    int64_t header[3];
    readArray(in, header, 3);
    if (header[0] != width_ || header[1] != height_)
        throw std::runtime_error("the film's state is " + std::to_string(header[0]) + "x" + std::to_string(header[1]) +
                                 ", the film " + std::to_string(width_) + "x" + std::to_string(height_));
    readArray(in, weights_, kBuckets);
    readArray(in, sum_.data(), sum_.size());
    readArray(in, buckets_.data(), buckets_.size());
    iterations_ = header[2];
}

FloatImage FilmAccumulator::image() const {
    FloatImage img(width_, height_);
    const double inv = iterations_ > 0 ? 1.0 / double(iterations_) : 0.0;
    for (size_t i = 0; i < sum_.size(); ++i) {
        RgbSum total;
        for (const RgbSum& c : sum_[i]) total.add(c);
        img.pixels[i] = total.scaled(inv);
    }
    return img;
}

FloatImage FilmAccumulator::componentImage(LightComponent component) const {
    FloatImage img(width_, height_);
    const double inv = iterations_ > 0 ? 1.0 / double(iterations_) : 0.0;
    for (size_t i = 0; i < sum_.size(); ++i) img.pixels[i] = sum_[i][size_t(component)].scaled(inv);
    return img;
}

bool FilmAccumulator::errorAvailable() const { return iterations_ >= kMinIterationsForError; }

/// The fit of one pixel's bucket sums: with B buckets of n_b
/// iterations each (bucket b holds the iterations i with i mod B = b, so every
/// bucket spans the whole run),
///   per bucket, the least-squares slope of Y_i on w_i,
///     beta_b = (sum w Y - n_b wbar_b Ybar_b) / (sum w^2 - n_b wbar_b^2);
///   the bias of the mean is beta wbar, beta = mean_b beta_b (wbar: mean w over
///   every iteration), and its square is estimated without the fit's noise by
///   the products of independent buckets' slopes,
///     bias2 = wbar^2 sum_{a != b} beta_a beta_b / (B (B - 1))
///           = (beta^2 - sum_b (beta_b - beta)^2 / (B (B - 1))) wbar^2,
///   and the same again with each bucket k left out (the jackknife of the
///   image's bias term);
///   the variance of the mean is the spread of the bucket means, each first
///   moved to the common wbar along the fitted slope:
///     c_b = Ybar_b - beta (wbar_b - wbar),  var = sum_b (c_b - c)^2 / (B (B - 1)).
/// Unbiased estimators have w = 0: no slope, and the bias terms are 0.
FilmAccumulator::PixelError FilmAccumulator::pixelError(size_t pixel) const {
    const Bucket* buckets = &buckets_[pixel * kBuckets];
    constexpr double B = kBuckets;
    double n = 0, wSum = 0, ySum = 0;
    for (int b = 0; b < kBuckets; ++b) {
        n += weights_[b].n;
        wSum += weights_[b].w;
        ySum += buckets[b].y;
    }
    const double wbar = wSum / n;
    double slopes[kBuckets], slopeSum = 0, slopeSquares = 0;
    for (int b = 0; b < kBuckets; ++b) {
        const BucketWeights& w = weights_[b];
        const double wb = w.w / w.n, yb = buckets[b].y / w.n, sxx = w.w2 - w.n * wb * wb;
        slopes[b] = sxx > 0 ? (buckets[b].wy - w.n * wb * yb) / sxx : 0;
        slopeSum += slopes[b];
        slopeSquares += slopes[b] * slopes[b];
    }
    const double beta = slopeSum / B;
    PixelError e;
    e.mean = ySum / n;
    // sum_{a != b} beta_a beta_b = (sum beta)^2 - sum beta^2, over all buckets or all but k.
    e.bias2 = (slopeSum * slopeSum - slopeSquares) / (B * (B - 1)) * wbar * wbar;
    double c[kBuckets], cMean = 0;
    for (int k = 0; k < kBuckets; ++k) {
        const double t = slopeSum - slopes[k], q = slopeSquares - slopes[k] * slopes[k];
        e.bias2WithoutBucket[k] = (t * t - q) / ((B - 1) * (B - 2)) * wbar * wbar;
        c[k] = buckets[k].y / weights_[k].n - beta * (weights_[k].w / weights_[k].n - wbar);
        cMean += c[k] / B;
    }
    double spread = 0;
    for (int b = 0; b < kBuckets; ++b) spread += (c[b] - cMean) * (c[b] - cMean);
    e.variance = spread / (B * (B - 1));
    return e;
}

double FilmAccumulator::estimatedError() const {
    if (!errorAvailable()) return INFINITY;
    double ySum = 0;
    for (const Bucket& b : buckets_) ySum += b.y;
    const double eps = accuracyEpsilon(ySum / double(iterations_) / double(sum_.size()));
    // The metric's terms, each (error^2) / (Y^2 + eps^2), summed over the image.
    double variance = 0, bias2 = 0, bias2WithoutBucket[kBuckets] = {};
    for (size_t p = 0; p < sum_.size(); ++p) {
        const PixelError e = pixelError(p);
        const double scale = 1 / (e.mean * e.mean + eps * eps);
        variance += e.variance * scale;
        bias2 += e.bias2 * scale;
        for (int k = 0; k < kBuckets; ++k) bias2WithoutBucket[k] += e.bias2WithoutBucket[k] * scale;
    }
    return std::sqrt((variance + significantBias2(bias2, bias2WithoutBucket)) / double(sum_.size()));
}

/// The image's bias term counts only beyond its own noise. Unbiased but noisy
/// (each pixel's extrapolates the fitted slope, and neighbouring pixels share
/// photons), it alone would make a render without bias look biased: it is taken
/// less one jackknife standard error (over the buckets left out), and at least 0,
///   max(0, S - sigma_J),  sigma_J^2 = (B - 1) / B sum_k (S_-k - mean_k S_-k)^2.
double FilmAccumulator::significantBias2(double bias2, const double (&bias2WithoutBucket)[kBuckets]) {
    constexpr double B = kBuckets;
    double mean = 0;
    for (double s : bias2WithoutBucket) mean += s / B;
    double spread = 0;
    for (double s : bias2WithoutBucket) spread += (s - mean) * (s - mean);
    return std::max(bias2 - std::sqrt((B - 1) / B * spread), 0.0);
}

std::vector<float> FilmAccumulator::errorImage() const {
    std::vector<float> out(sum_.size(), INFINITY);
    if (!errorAvailable()) return out;
    for (size_t p = 0; p < out.size(); ++p) {
        const PixelError e = pixelError(p);
        out[p] = float(std::sqrt(std::max(e.variance + e.bias2, 0.0)));
    }
    return out;
}

}  // namespace spbpm
