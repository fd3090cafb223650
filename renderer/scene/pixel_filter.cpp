#include "scene/pixel_filter.h"
#include <algorithm>
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {
namespace {

constexpr int kBinsPerPixel = 64;

}  // namespace

PixelFilter::PixelFilter(Type type, double radius, double stddev)
    : type_(type), radius_(radius), stddev_(stddev), reach_(std::ceil(2 * radius) / 2) {}

// Keys of the `rfilter` block (Mitsuba's reconstruction filters):
// | key    | default            | range     | meaning                                           |
// |--------|--------------------|-----------|---------------------------------------------------|
// | type   | box                | box, tent, gaussian | the filter                              |
// | radius | box 0.5, tent 1    | [0.001, 16] | box, tent: where the filter ends, in pixels       |
// | stddev | 0.5                | [0.001, 4] | gaussian: its standard deviation; it ends at 4x   |
PixelFilter PixelFilter::create(const SceneNode& node) {
    const Type type = node.getEnum("type", Type::Box, kPixelFilterNames);
    PixelFilter filter;
    if (type == Type::Gaussian) {
        if (node.has("radius")) node.failAt("radius", "a gaussian ends at 4 stddev: give its stddev");
        const double stddev = node.getNumberIn("stddev", 0.5, 1e-3, 4);
        filter = PixelFilter(type, 4 * stddev, stddev);
    } else {
        if (node.has("stddev")) node.failAt("stddev", "only a gaussian has a stddev");
        filter = PixelFilter(type, node.getNumberIn("radius", type == Type::Box ? 0.5 : 1.0, 1e-3, 16));
    }
    node.finish();
    return filter;
}

double PixelFilter::eval(double x) const {
    x = std::abs(x);
    switch (type_) {
        case Type::Box: return x < radius_ ? 1 : 0;
        case Type::Tent: return std::max(0.0, 1 - x / radius_);
        case Type::Gaussian: {
            const double alpha = -1 / (2 * stddev_ * stddev_);
            return std::max(0.0, std::exp(alpha * x * x) - std::exp(alpha * radius_ * radius_));
        }
    }
    return 0;
}

/// Antiderivatives on [-radius, radius]: box x, tent x - x|x| / 2r, gaussian
/// sigma sqrt(pi / 2) erf(x / (sigma sqrt 2)) - bias x.
double PixelFilter::integral(double a, double b) const {
    a = std::clamp(a, -radius_, radius_);
    b = std::clamp(b, -radius_, radius_);
    auto antiderivative = [&](double x) {
        switch (type_) {
            case Type::Box: return x;
            case Type::Tent: return x - x * std::abs(x) / (2 * radius_);
            case Type::Gaussian: {
                const double bias = std::exp(-radius_ * radius_ / (2 * stddev_ * stddev_));
                return stddev_ * std::sqrt(M_PI / 2) * std::erf(x / (stddev_ * std::sqrt(2.0))) - bias * x;
            }
        }
        return 0.0;
    };
    return std::max(0.0, antiderivative(b) - antiderivative(a));
}

/// The mass table over [-reach, reach], whose bin edges fall on every half pixel,
/// so that each pixel's cut (at the film's edges) is exactly a range of bins.
void PixelFilter::prepare(int width, int height) {
    if (type_ == Type::Box && radius_ == 0.5) return;  // uniform in the pixel: no table
    const int bins = int(std::lround(2 * reach_ * kBinsPerPixel));
    const double h = 1.0 / kBinsPerPixel;
    binMass_.assign(size_t(bins), 0);
    cumulative_.assign(size_t(bins) + 1, 0);
    for (int i = 0; i < bins; ++i) {
        const double a = -reach_ + i * h;
        binMass_[size_t(i)] = integral(a, a + h);
        cumulative_[size_t(i) + 1] = cumulative_[size_t(i)] + binMass_[size_t(i)];
    }
    for (auto [axis, n] : {std::pair{&x_, width}, {&y_, height}}) {
        axis->first.resize(size_t(n));
        axis->end.resize(size_t(n));
        for (int k = 0; k < n; ++k) {
            const double lo = std::max(-reach_, -(k + 0.5)), hi = std::min(reach_, n - k - 0.5);
            axis->first[size_t(k)] = int(std::lround((lo + reach_) * kBinsPerPixel));
            axis->end[size_t(k)] = int(std::lround((hi + reach_) * kBinsPerPixel));
        }
    }
}

/// An offset with density binMass / (h M) in its bin, M the cut's mass: its
/// weight f / (M q) = f h / binMass.
void PixelFilter::sampleAxis(const Axis& axis, int pixel, float u, float& x, float& weight) const {
    const int first = axis.first[size_t(pixel)], end = axis.end[size_t(pixel)];
    const double lo = cumulative_[size_t(first)], hi = cumulative_[size_t(end)];
    const double target = lo + double(u) * (hi - lo);
    // the bin whose mass holds the target: cumulative[bin] <= target < cumulative[bin + 1]
    auto it = std::upper_bound(cumulative_.begin() + first, cumulative_.begin() + end, target);
    auto bin = size_t(std::max<ptrdiff_t>(it - cumulative_.begin() - 1, first));
    while (binMass_[bin] == 0 && bin > size_t(first)) --bin;  // u at the cut's very end
    const double within = std::clamp((target - cumulative_[bin]) / binMass_[bin], 0.0, 1.0);
    const double offset = -reach_ + (double(bin) + within) / kBinsPerPixel;
    x = float(pixel + 0.5 + offset);
    weight = float(eval(offset) / (binMass_[bin] * kBinsPerPixel));
}

double PixelFilter::pdfAxis(const Axis& axis, int pixel, double x) const {
    const int first = axis.first[size_t(pixel)], end = axis.end[size_t(pixel)];
    const auto bin = int(std::floor((x - (pixel + 0.5) + reach_) * kBinsPerPixel));
    if (bin < first || bin >= end) return 0;  // beyond the filter, or cut at the film's edge
    return binMass_[size_t(bin)] * kBinsPerPixel / (cumulative_[size_t(end)] - cumulative_[size_t(first)]);
}

double PixelFilter::pdf(int px, int py, double x, double y) const {
    if (cumulative_.empty()) return x >= px && x < px + 1 && y >= py && y < py + 1 ? 1 : 0;
    return pdfAxis(x_, px, x) * pdfAxis(y_, py, y);
}

PixelFilter::Sample PixelFilter::sample(int px, int py, Vec2 u) const {
    if (cumulative_.empty()) return {float(px) + u.x, float(py) + u.y, 1};
    Sample s;
    float wx, wy;
    sampleAxis(x_, px, u.x, s.x, wx);
    sampleAxis(y_, py, u.y, s.y, wy);
    s.weight = wx * wy;
    return s;
}

}  // namespace spbpm
