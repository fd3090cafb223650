#include "media/volume_emission.h"
#include <algorithm>
#include <cmath>
#include "core/blackbody.h"

namespace spbpm {

VolumeEmission::VolumeEmission(std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld)
    : grid_(std::move(grid)), indexToWorld_(indexToWorld), worldToIndex_(indexToWorld.inverse()) {}

std::unique_ptr<VolumeEmission> VolumeEmission::ofEmissionGrid(std::vector<std::unique_ptr<DensityGrid>> grids,
                                                               const Transform& indexToWorld, Rgb colour, float emissionScale) {
    std::unique_ptr<VolumeEmission> e(new VolumeEmission(std::move(grids.back()), indexToWorld));
    if (grids.size() == 4)
        for (int c = 0; c < 3; ++c) e->rgb_[size_t(c)] = std::move(grids[size_t(c)]);
    e->colour_ = colour * emissionScale;
    return e;
}

namespace {

/// The largest value the grid holds.
float largestValue(const SparseGrid& grid) {
    float largest = 0;
    for (std::size_t b = 0; b < grid.brickCount(); ++b) {
        const float* v = grid.brickValues(std::int32_t(b));
        largest = std::max(largest, *std::max_element(v, v + SparseGrid::kBrickValues));
    }
    return largest;
}

}  // namespace

std::unique_ptr<VolumeEmission> VolumeEmission::ofTemperatureGrid(std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld,
                                                                  float temperatureScale, float temperatureOffset,
                                                                  float emissionScale) {
    std::unique_ptr<VolumeEmission> e(new VolumeEmission(std::move(grid), indexToWorld));
    e->temperature_ = true;
    e->kelvinScale_ = temperatureScale;
    e->kelvinOffset_ = temperatureOffset;
    const float hottest = temperatureScale * largestValue(e->grid_->voxels()) + temperatureOffset;
    if (!(hottest > 0)) return e;  // nothing glows: an empty table reads as black
    e->kelvinStep_ = hottest / float(kTemperatureSteps - 1);
    e->blackbody_.resize(kTemperatureSteps);
    for (int i = 1; i < kTemperatureSteps; ++i) {
        const Vec3 b = blackbodyRgb(double(i) * e->kelvinStep_);
        e->blackbody_[std::size_t(i)] = Rgb(b.x, b.y, b.z) * emissionScale;
    }
    e->glowsAtZero_ = temperatureOffset > 0;
    return e;
}

Rgb VolumeEmission::radiance(float value) const {
    if (!temperature_) return colour_ * value;  // (of a colour grid: an upper bound's stand-in, its luminance times the colour)
    if (blackbody_.empty()) return Rgb(0);
    const float x = (kelvinScale_ * value + kelvinOffset_) / kelvinStep_;
    if (!(x > 0)) return Rgb(0);
    const float i = std::min(std::floor(x), float(kTemperatureSteps - 2)), f = std::min(x - i, 1.0f);
    const Rgb& a = blackbody_[std::size_t(i)];
    const Rgb& b = blackbody_[std::size_t(i) + 1];
    return a + (b - a) * f;
}

bool VolumeEmission::finite() const {
    if (rgb_[0]) {
        const Rgb largest(largestValue(rgb_[0]->voxels()), largestValue(rgb_[1]->voxels()), largestValue(rgb_[2]->voxels()));
        return (colour_ * largest).isFinite();
    }
    if (!temperature_) return (colour_ * largestValue(grid_->voxels())).isFinite();
    for (const Rgb& b : blackbody_)
        if (!b.isFinite()) return false;
    return true;
}

EmitterSampler VolumeEmission::sampler() const {
    return EmitterSampler::ofGrid(grid_->voxels(), indexToWorld_, [this](float v) { return double(luminance(radiance(v))); });
}

}  // namespace spbpm
