#include "lights/light_sampler.h"

namespace spbpm {

LightSampler::LightSampler(const std::vector<const Light*>& lights) {
    std::vector<double> weights;
    for (const Light* l : lights) {
        double w = luminance(l->power());
        if (!(w > 0)) continue;  // a black light can be skipped: it adds nothing
        index_[l] = lights_.size();
        lights_.push_back(l);
        weights.push_back(w);
    }
    distribution_ = Distribution1D(weights);
}

std::pair<const Light*, float> LightSampler::sample(float& u) const {
    size_t i = distribution_.sample(u);
    return {lights_[i], distribution_.probability(i)};
}

float LightSampler::probability(const Light* light) const {
    auto it = index_.find(light);
    return it == index_.end() ? 0.0f : distribution_.probability(it->second);
}

}  // namespace spbpm
