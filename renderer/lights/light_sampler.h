// Chooses a light in proportion to its power (luminance of its flux), for forward
// rays and for direct light alike.
#pragma once
#include <unordered_map>
#include <vector>
#include "core/distribution.h"
#include "lights/light.h"

namespace spbpm {

class LightSampler {
public:
    LightSampler() = default;
    explicit LightSampler(const std::vector<const Light*>& lights);

    bool empty() const { return lights_.empty(); }
    /// A light and its probability; u is rescaled for reuse.
    std::pair<const Light*, float> sample(float& u) const;
    float probability(const Light* light) const;

private:
    std::vector<const Light*> lights_;
    Distribution1D distribution_;
    std::unordered_map<const Light*, size_t> index_;
};

}  // namespace spbpm
