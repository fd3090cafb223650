#include "integrators/common/film_accumulator.h"
#include <algorithm>
#include <atomic>
#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include "output/accuracy.h"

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
///   beta = mean_b beta_b, with var(beta) = sum_b (beta_b - beta)^2 / (B (B - 1));
///   the bias of the mean is beta * wbar (wbar: mean w over every iteration), and
///   (beta^2 - var(beta)) wbar^2 estimates its square without the fit's noise;
///   the variance of the mean is the spread of the bucket means, each first
///   moved to the common wbar along the fitted slope:
///     c_b = Ybar_b - beta (wbar_b - wbar),  var = sum_b (c_b - c)^2 / (B (B - 1)).
/// Unbiased estimators have w = 0: no slope, and the bias term is 0.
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
    double slopes[kBuckets], beta = 0;
    for (int b = 0; b < kBuckets; ++b) {
        const BucketWeights& w = weights_[b];
        const double wb = w.w / w.n, yb = buckets[b].y / w.n, sxx = w.w2 - w.n * wb * wb;
        slopes[b] = sxx > 0 ? (buckets[b].wy - w.n * wb * yb) / sxx : 0;
        beta += slopes[b] / B;
    }
    double slopeSpread = 0, c[kBuckets], cMean = 0;
    for (int b = 0; b < kBuckets; ++b) {
        slopeSpread += (slopes[b] - beta) * (slopes[b] - beta);
        c[b] = buckets[b].y / weights_[b].n - beta * (weights_[b].w / weights_[b].n - wbar);
        cMean += c[b] / B;
    }
    double spread = 0;
    for (int b = 0; b < kBuckets; ++b) spread += (c[b] - cMean) * (c[b] - cMean);
    return {ySum / n, spread / (B * (B - 1)), (beta * beta - slopeSpread / (B * (B - 1))) * wbar * wbar};
}

std::vector<FilmAccumulator::PixelError> FilmAccumulator::pixelErrors() const {
    std::vector<PixelError> out(sum_.size());
    for (size_t p = 0; p < out.size(); ++p) out[p] = pixelError(p);
    return out;
}

double FilmAccumulator::estimatedError() const {
    if (!errorAvailable()) return INFINITY;
    const std::vector<PixelError> e = pixelErrors();
    double meanY = 0;
    for (const PixelError& p : e) meanY += p.mean;
    const double eps = accuracyEpsilon(meanY / double(e.size()));
    // The metric's terms, each (error^2) / (Y^2 + eps^2). A pixel's bias term,
    // with its fit's noise taken out, is unbiased but noisy and may be negative:
    // only the image's sum of them is bounded below by 0.
    double variance = 0, bias2 = 0;
    for (const PixelError& p : e) {
        variance += p.variance / (p.mean * p.mean + eps * eps);
        bias2 += p.bias2 / (p.mean * p.mean + eps * eps);
    }
    return std::sqrt((variance + std::max(bias2, 0.0)) / double(e.size()));
}

std::vector<float> FilmAccumulator::errorImage() const {
    std::vector<float> out(sum_.size(), INFINITY);
    if (!errorAvailable()) return out;
    const std::vector<PixelError> e = pixelErrors();
    for (size_t p = 0; p < e.size(); ++p) out[p] = float(std::sqrt(std::max(e[p].variance + e[p].bias2, 0.0)));
    return out;
}

}  // namespace spbpm
