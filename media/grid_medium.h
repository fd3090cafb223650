// A heterogeneous medium from a density grid (an OpenVDB grid, or a Mitsuba .vol file's cells):
//   sigma_t(x) = scale * density(x) * sigma_t,   sigma_s(x) = albedo * a(x) * sigma_t(x),
// a(x) an OpenVDB file's optional albedo grid (else 1), emitting sigma_a(x) Le(x) where
// it has an emission or temperature grid (volume_emission.h),
// with density sampled in the grid's index space (density_grid.h), placed by the
// grid's own index-to-world transform and then the optional `transform`.
#pragma once
#include "media/density_grid.h"
#include "media/medium.h"
#include "media/volume_emission.h"

namespace spbpm {

class GridMedium final : public Medium {
public:
    /// indexToWorld: the whole placement (the optional transform times the grid's own).
    GridMedium(std::string name, std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld, Rgb sigmaT,
               Rgb albedo, PhaseFunction phase);
    ~GridMedium() override;
    /// An albedo grid a(x), placed by its own index-to-world map after the same `transform`.
    void setAlbedoGrid(std::unique_ptr<DensityGrid> albedoGrid, const Transform& albedoToWorld);
    /// Light the medium emits: the source sigma_a(x) Le(x).
    void setEmission(std::unique_ptr<VolumeEmission> emission);
    /// `{type: vdb, file, grid, albedo_grid, scale, sigma_t, albedo, phase, transform}`, and
    /// its emission: `emission_grid` or `temperature_grid` with their scales.
    static std::unique_ptr<Medium> create(const std::string& name, const SceneNode& node);
    /// `{type: vol, file, use_grid_bbox, scale, sigma_t, albedo, phase, transform}`:
    /// a Mitsuba .vol grid of cells (DensityGrid::ofCells) in the unit cube.
    static std::unique_ptr<Medium> createVol(const std::string& name, const SceneNode& node);

    MediumCoefficients at(Vec3 p) const override;
    MajorantIterator majorants(Vec3 o, Vec3 d, float tMax) const override { return {majorants_, o, d, tMax}; }
    Rgb transmittance(Vec3 o, Vec3 d, float tMax, Rng& rng) const override;

private:
    std::unique_ptr<DensityGrid> grid_;
    Transform worldToIndex_;
    Rgb sigmaT_, sigmaS_;
    MajorantTree majorants_;
    std::unique_ptr<DensityGrid> albedoGrid_;  // or nullptr: a(x) = 1
    Transform worldToAlbedoIndex_;
    std::unique_ptr<VolumeEmission> emission_;  // or nullptr: it emits nothing
};

}  // namespace spbpm
