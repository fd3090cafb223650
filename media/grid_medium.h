// A heterogeneous medium from a density grid (an OpenVDB grid, or a Mitsuba .vol file's cells):
//   sigma_t(x) = scale * density(x) * sigma_t,   sigma_s(x) = albedo * a(x) * sigma_t(x),
// a(x) an OpenVDB file's optional albedo grid (else 1),
// with density sampled in the grid's index space (density_grid.h), placed by the
// grid's own index-to-world transform and then the optional `transform`.
#pragma once
#include "media/density_grid.h"
#include "media/medium.h"

namespace spbpm {

class GridMedium final : public Medium {
public:
    /// indexToWorld: the whole placement (the optional transform times the grid's own).
    GridMedium(std::string name, std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld, Rgb sigmaT,
               Rgb albedo, PhaseFunction phase);
    /// With an albedo grid, placed by its own index-to-world map after the same `transform`.
    GridMedium(std::string name, std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld, Rgb sigmaT,
               Rgb albedo, PhaseFunction phase, std::unique_ptr<DensityGrid> albedoGrid, const Transform& albedoToWorld);
    ~GridMedium() override;
    /// `{type: vdb, file, grid, albedo_grid, scale, sigma_t, albedo, phase, transform}`.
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
};

}  // namespace spbpm
