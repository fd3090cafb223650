// The radiance Le(p) that a medium emits; the radiative transfer equation's
// source term is sigma_a(p) Le(p) (emission and absorption in equilibrium, as
// Kirchhoff's law has it: a thick medium at temperature T glows at B(T)):
//   dL/ds = -sigma_t L + sigma_s (phase-weighted in-scattering) + sigma_a Le.
// Le comes from a colour (homogeneous media), or from a grid of the medium's
// file, trilinear in its index space:
//   emission grid:     Le(p) = emission_scale * e(p) * colour, e a float grid or a
//                      vec3 one (then Le = emission_scale * colour * (e_r, e_g, e_b))
//   temperature grid:  Le(p) = emission_scale * B(temperature_scale * T(p) + temperature_offset),
// B the linear sRGB of blackbody light (core/blackbody.h), 0 at or below 0 K;
// and Le = 0 beyond one voxel of the grid's active ones (as the density is 0
// there), so that the bricks an EmitterSampler draws from hold all its light.
// B is tabulated at kTemperatureSteps kelvins up to the grid's hottest, linear
// between them (within 1e-4 of Planck's law).
#pragma once
#include <array>
#include <memory>
#include <vector>
#include "core/rgb.h"
#include "core/transform.h"
#include "media/density_grid.h"
#include "media/emitter_sampler.h"

namespace spbpm {

class VolumeEmission {
public:
    static constexpr int kTemperatureSteps = 4096;

    /// Le = emission_scale * e(p) * colour: grids holds e, or e's three components
    /// and their luminance (DensityGrid::loadAll's channels of a vec3 grid).
    static std::unique_ptr<VolumeEmission> ofEmissionGrid(std::vector<std::unique_ptr<DensityGrid>> grids,
                                                          const Transform& indexToWorld, Rgb colour, float emissionScale);
    /// Le = emission_scale * B(temperature_scale * T + temperature_offset).
    static std::unique_ptr<VolumeEmission> ofTemperatureGrid(std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld,
                                                             float temperatureScale, float temperatureOffset,
                                                             float emissionScale);

    /// Le at world point p: 0 outside the grid's bricks (where no voxel within one is
    /// active), even where temperature_offset would make 0 K glow.
    Rgb Le(Vec3 p) const {
        const Vec3 q = worldToIndex_.point(p);
        if (rgb_[0]) return colour_ * Rgb(rgb_[0]->density(q), rgb_[1]->density(q), rgb_[2]->density(q));
        if (glowsAtZero_ && grid_->voxels().brickIdAt(q) == SparseGrid::kAbsent) return Rgb(0);
        return radiance(grid_->density(q));
    }
    /// Whether Le is finite everywhere (a scale may overflow it).
    bool finite() const;
    /// Draws points over the grid's bricks by their radiance's luminance.
    EmitterSampler sampler() const;

private:
    VolumeEmission(std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld);
    /// Le of a grid value.
    Rgb radiance(float value) const;

    std::unique_ptr<DensityGrid> grid_;  // e, the temperature, or (a colour grid's) the luminance of e
    std::array<std::unique_ptr<DensityGrid>, 3> rgb_;  // a colour grid's components, or none
    Transform indexToWorld_, worldToIndex_;
    bool temperature_ = false;         // the grid holds temperatures, not emission
    bool glowsAtZero_ = false;         // a value of 0 has Le > 0 (a positive temperature_offset)
    Rgb colour_;                       // emission grid: emission_scale * colour
    float kelvinScale_ = 0, kelvinOffset_ = 0;
    std::vector<Rgb> blackbody_;       // temperature grid: emission_scale * B at kelvin i * kelvinStep_
    float kelvinStep_ = 1;
};

}  // namespace spbpm
