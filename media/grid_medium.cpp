#include "media/grid_medium.h"
#include <stdexcept>
#include "media/tracking.h"
#include "media/vol_file.h"
#include "core/scene_node.h"

namespace spbpm {

GridMedium::GridMedium(std::string name, std::unique_ptr<DensityGrid> grid, const Transform& indexToWorld, Rgb sigmaT,
                       Rgb albedo, PhaseFunction phase)
    : Medium(std::move(name), phase, sigmaT.r == sigmaT.g && sigmaT.g == sigmaT.b), grid_(std::move(grid)),
      worldToIndex_(indexToWorld.inverse()), sigmaT_(sigmaT), sigmaS_(sigmaT * albedo) {
    buildMajorants();
}

GridMedium::~GridMedium() = default;

namespace {

/// What the `vdb` and `vol` media share: the extinction and albedo per unit
/// density, the phase function, and the placement after the grid's own.
struct GridCoefficients {
    Rgb sigmaT, albedo;
    Transform transform;
    PhaseFunction phase;
};

GridCoefficients readGridCoefficients(const SceneNode& node) {
    GridCoefficients c;
    c.sigmaT = node.getRgbIn("sigma_t", Rgb(1), 0, INFINITY) * float(node.getNumberIn("scale", 1, 0, INFINITY));
    c.albedo = node.getRgbIn("albedo", Rgb(1), 0, 1);
    c.transform = node.getTransform("transform");
    if (c.transform.determinant3() == 0) node.failAt("transform", "is singular");
    c.phase = PhaseFunction::ofMedium(node);
    return c;
}

/// Index (x, y, z) of a .vol file's grid, the centre of cell (x, y, z), in the unit
/// cube where Mitsuba's gridvolume lays its cells, ((x, y, z) + 1/2) / res, or in
/// the file's own box when useFileBox (Mitsuba's use_grid_bbox).
Transform volIndexToLocal(const VolFile& vol, bool useFileBox) {
    Vec3 lower(0, 0, 0), extent(1, 1, 1);
    if (useFileBox) lower = vol.boxLower, extent = vol.boxUpper - vol.boxLower;
    const Vec3 cell(extent.x / float(vol.resolution[0]), extent.y / float(vol.resolution[1]), extent.z / float(vol.resolution[2]));
    return Transform::translate(lower) * Transform::scale(cell) * Transform::translate(Vec3(0.5f, 0.5f, 0.5f));
}

/// The .vol file's one channel as densities; a file of more channels or a
/// negative value is an error at `file`, naming the cell.
std::unique_ptr<DensityGrid> volDensity(const VolFile& vol, const std::string& path, const SceneNode& node,
                                        const Transform& indexToWorld) {
    if (vol.channels != 1)
        node.failAt("file", path + ": it has " + std::to_string(vol.channels) +
                                " channels; a density grid has 1 (spbpm does not render colour extinction grids)");
    const size_t nx = size_t(vol.resolution[0]), ny = size_t(vol.resolution[1]);
    for (size_t i = 0; i < vol.values.size(); ++i)
        if (vol.values[i] < 0)
            node.failAt("file", path + ": cell (" + std::to_string(i % nx) + ", " + std::to_string(i / nx % ny) + ", " +
                                    std::to_string(i / nx / ny) + ") holds " + std::to_string(vol.values[i]) +
                                    "; densities must be non-negative");
    return DensityGrid::ofCells(vol.resolution, vol.values, indexToWorld);
}

}  // namespace

// Keys of the `vdb` medium:
// | key       | default   | range         | meaning                                   |
// |-----------|-----------|---------------|-------------------------------------------|
// | file      | required  |               | the OpenVDB file                          |
// | grid      | density   |               | the name of the float grid in it          |
// | scale     | 1         | [0, inf)      | multiplies the density                    |
// | sigma_t   | 1         | [0, inf)      | extinction at density 1, a colour         |
// | albedo    | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t      |
// | phase     | isotropic | isotropic, hg | the phase function, a mapping with a type |
// | transform | identity  |               | applied after the grid's own transform    |
std::unique_ptr<Medium> GridMedium::create(const std::string& name, const SceneNode& node) {
    std::string file = node.resolvePath(node.getString("file"));
    std::string gridName = node.getString("grid", "density");
    const GridCoefficients c = readGridCoefficients(node);
    node.finish();
    std::unique_ptr<DensityGrid> grid;
    try {
        grid = DensityGrid::load(file, gridName);
    } catch (const std::runtime_error& e) {
        node.failAt("file", e.what());
    }
    Transform indexToWorld = c.transform * grid->indexToWorld();
    return std::make_unique<GridMedium>(name, std::move(grid), indexToWorld, c.sigmaT, c.albedo, c.phase);
}

// Keys of the `vol` medium:
// | key           | default   | range         | meaning                                                       |
// |---------------|-----------|---------------|---------------------------------------------------------------|
// | file          | required  |               | the Mitsuba .vol file, of one channel: the density            |
// | use_grid_bbox | false     |               | the cells fill the file's bounding box, not the unit cube     |
// | scale         | 1         | [0, inf)      | multiplies the density                                        |
// | sigma_t       | 1         | [0, inf)      | extinction at density 1, a colour                             |
// | albedo        | 1         | [0, 1]        | a colour: sigma_s = albedo * sigma_t                          |
// | phase         | isotropic | isotropic, hg | the phase function, a mapping with a type                     |
// | transform     | identity  |               | places the unit cube (or the file's box) in the world         |
std::unique_ptr<Medium> GridMedium::createVol(const std::string& name, const SceneNode& node) {
    std::string file = node.resolvePath(node.getString("file"));
    const bool useFileBox = node.getBool("use_grid_bbox", false);
    const GridCoefficients c = readGridCoefficients(node);
    node.finish();
    VolFile vol;
    try {
        vol = readVolFile(file);
    } catch (const std::runtime_error& e) {
        node.failAt("file", e.what());
    }
    const Vec3 extent = vol.boxUpper - vol.boxLower;
    if (useFileBox && !(extent.x > 0 && extent.y > 0 && extent.z > 0))
        node.failAt("use_grid_bbox", file + ": the file's bounding box is empty on an axis");
    std::unique_ptr<DensityGrid> grid = volDensity(vol, file, node, c.transform * volIndexToLocal(vol, useFileBox));
    const Transform indexToWorld = grid->indexToWorld();
    return std::make_unique<GridMedium>(name, std::move(grid), indexToWorld, c.sigmaT, c.albedo, c.phase);
}

MediumCoefficients GridMedium::at(Vec3 p) const {
    float density = grid_->density(worldToIndex_.point(p));
    return {sigmaT_ * density, sigmaS_ * density};
}

Rgb GridMedium::transmittance(Vec3 o, Vec3 d, float tMax, Rng& rng) const {
    return ratioTrackingTransmittance(*this, o, d, tMax, rng);
}

/// Majorant cell c covers index coordinates [L + c B, L + (c + 1) B) with
/// L = activeLower - 1; trilinear interpolation there reads voxels up to
/// L + (c + 1) B, so the cell's bound is the maximum over that inclusive box.
/// Density is zero outside (activeLower - 1, activeUpper + 1).
///
/// B is as small as the cell budget allows: a cell's bound holds over its
/// whole box, so a ray through the empty part of a cell that a dense wisp
/// touches takes (bound x length) null collisions. With 8-voxel cells, a sheet
/// of extinction 1e4 one voxel thick made the empty box around it 50 times
/// slower to render (bench/medium_cliff.cpp); a finer cell costs one DDA step.
void GridMedium::buildMajorants() {
    IndexCoord lo = grid_->activeLower(), hi = grid_->activeUpper();
    if (lo[0] > hi[0]) return;  // no active voxel: an empty medium
    auto resolution = [&](int B) {
        std::array<int, 3> res;
        for (int a = 0; a < 3; ++a) res[a] = (hi[a] + 1 - (lo[a] - 1) + B - 1) / B;
        return res;
    };
    int B = 1;
    for (std::array<int, 3> r = resolution(B); int64_t(r[0]) * r[1] * r[2] > kMaxMajorantCells; r = resolution(B)) B *= 2;
    const std::array<int, 3> res = resolution(B);
    std::vector<float> mu(size_t(res[0]) * res[1] * res[2]);
    float sigmaMax = sigmaT_.maxValue();
    size_t i = 0;
    for (int z = 0; z < res[2]; ++z)
        for (int y = 0; y < res[1]; ++y)
            for (int x = 0; x < res[0]; ++x) {
                IndexCoord c0{lo[0] - 1 + x * B, lo[1] - 1 + y * B, lo[2] - 1 + z * B};
                IndexCoord c1{c0[0] + B, c0[1] + B, c0[2] + B};
                mu[i++] = grid_->maxValue(c0, c1) * sigmaMax;
            }
    Vec3 lower(float(lo[0] - 1), float(lo[1] - 1), float(lo[2] - 1));
    majorants_ = MajorantGrid(worldToIndex_, lower, float(B), res, std::move(mu));
}

}  // namespace spbpm
