// A discrete distribution over weights, sampled by inverting its CDF.
#pragma once
#include <algorithm>
#include <vector>

namespace spbpm {

class Distribution1D {
public:
    Distribution1D() = default;
    explicit Distribution1D(const std::vector<double>& weights) {
        cdf_.resize(weights.size() + 1, 0.0);
        for (size_t i = 0; i < weights.size(); ++i) cdf_[i + 1] = cdf_[i] + std::max(0.0, weights[i]);
        total_ = cdf_.back();
        if (total_ > 0)
            for (double& c : cdf_) c /= total_;
    }

    size_t size() const { return cdf_.empty() ? 0 : cdf_.size() - 1; }
    double total() const { return total_; }
    float probability(size_t i) const { return float(cdf_[i + 1] - cdf_[i]); }

    /// Picks index i with probability weight_i / total; u is rescaled in place to a
    /// fresh uniform number in [0, 1), so one random number can serve twice.
    size_t sample(float& u) const {
        auto it = std::upper_bound(cdf_.begin(), cdf_.end(), double(u));
        size_t i = std::clamp<size_t>(size_t(it - cdf_.begin()) - 1, 0, size() - 1);
        while (probability(i) == 0 && i > 0) --i;  // u landed exactly on a zero-weight bin
        double width = cdf_[i + 1] - cdf_[i];
        u = width > 0 ? std::min(float((u - cdf_[i]) / width), 0x1.fffffep-1f) : 0.0f;
        return i;
    }

private:
    std::vector<double> cdf_;
    double total_ = 0;
};

}  // namespace spbpm
