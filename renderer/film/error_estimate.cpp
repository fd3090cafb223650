#include "film/error_estimate.h"
#include <algorithm>
#include <cmath>
#include "film/accuracy.h"

namespace spbpm {
namespace {

constexpr int kBuckets = FilmSums::kBuckets;

/// Mean luminance, variance of the mean and squared bias of a pixel, and the
/// squared bias again with each bucket left out.
struct PixelError {
    double mean, variance, bias2, bias2WithoutBucket[kBuckets];
};

bool errorAvailable(const FilmSums& s) { return s.iterations >= kMinIterationsForError; }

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
PixelError pixelError(const FilmSums& s, size_t pixel) {
    const FilmSums::Bucket* buckets = s.bucketsOf(pixel);
    const auto& weights = s.weights;
    constexpr double B = kBuckets;
    double n = 0, wSum = 0, ySum = 0;
    for (int b = 0; b < kBuckets; ++b) {
        n += weights[size_t(b)].n;
        wSum += weights[size_t(b)].w;
        ySum += buckets[b].y;
    }
    const double wbar = wSum / n;
    double slopes[kBuckets], slopeSum = 0, slopeSquares = 0;
    for (int b = 0; b < kBuckets; ++b) {
        const FilmSums::BucketWeights& w = weights[size_t(b)];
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
        c[k] = buckets[k].y / weights[size_t(k)].n - beta * (weights[size_t(k)].w / weights[size_t(k)].n - wbar);
        cMean += c[k] / B;
    }
    double spread = 0;
    for (int b = 0; b < kBuckets; ++b) spread += (c[b] - cMean) * (c[b] - cMean);
    e.variance = spread / (B * (B - 1));
    return e;
}

/// The image's bias term counts only beyond its own noise. Unbiased but noisy
/// (each pixel's extrapolates the fitted slope, and neighbouring pixels share
/// photons), it alone would make a render without bias look biased: it is taken
/// less one jackknife standard error (over the buckets left out), and at least 0,
///   max(0, S - sigma_J),  sigma_J^2 = (B - 1) / B sum_k (S_-k - mean_k S_-k)^2.
double significantBias2(double bias2, const double (&bias2WithoutBucket)[kBuckets]) {
    constexpr double B = kBuckets;
    double mean = 0;
    for (double s : bias2WithoutBucket) mean += s / B;
    double spread = 0;
    for (double s : bias2WithoutBucket) spread += (s - mean) * (s - mean);
    return std::max(bias2 - std::sqrt((B - 1) / B * spread), 0.0);
}

}  // namespace

double estimatedError(const FilmAccumulator& film) {
    const FilmSums& s = film.sums();
    if (!errorAvailable(s)) return INFINITY;
    double ySum = 0;
    for (const FilmSums::Bucket& b : s.buckets) ySum += b.y;
    const double eps = accuracyEpsilon(ySum / double(s.iterations) / double(s.pixelCount()));
    // The metric's terms, each (error^2) / (Y^2 + eps^2), summed over the image.
    double variance = 0, bias2 = 0, bias2WithoutBucket[kBuckets] = {};
    for (size_t p = 0; p < s.pixelCount(); ++p) {
        const PixelError e = pixelError(s, p);
        const double scale = 1 / (e.mean * e.mean + eps * eps);
        variance += e.variance * scale;
        bias2 += e.bias2 * scale;
        for (int k = 0; k < kBuckets; ++k) bias2WithoutBucket[k] += e.bias2WithoutBucket[k] * scale;
    }
    return std::sqrt((variance + significantBias2(bias2, bias2WithoutBucket)) / double(s.pixelCount()));
}

std::vector<float> errorImage(const FilmAccumulator& film) {
    const FilmSums& s = film.sums();
    std::vector<float> out(s.pixelCount(), INFINITY);
    if (!errorAvailable(s)) return out;
    // Each pixel's bias term by the image's rule: only beyond its own noise.
    // Taken whole, its noise (it may be negative) would cancel the variance of
    // most pixels and inflate that of a few.
    for (size_t p = 0; p < out.size(); ++p) {
        const PixelError e = pixelError(s, p);
        out[p] = float(std::sqrt(e.variance + significantBias2(e.bias2, e.bias2WithoutBucket)));
    }
    return out;
}

}  // namespace spbpm
