// A scalar density grid read from an OpenVDB file, sampled as the scene format
// says: trilinear in index space with voxel centres at integer index coordinates
// (OpenVDB's box sampler), and zero outside the grid's active voxels; or a grid
// of cells from a Mitsuba .vol file (ofCells). OpenVDB's headers stay in
// density_grid.cpp; this header is all the rest of spbpm sees.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>
#include "core/transform.h"
#include "core/vector.h"

namespace spbpm {

using IndexCoord = std::array<int, 3>;

class DensityGrid {
public:
    /// Reads the float grid `gridName` of an OpenVDB file. Throws std::runtime_error
    /// with a message "PATH: grid 'NAME': reason" when the file cannot be read, holds
    /// no float grid of that name, has a non-affine transform, or holds a negative,
    /// NaN or infinite value (the message names the voxel's index coordinate).
    static std::unique_ptr<DensityGrid> load(const std::string& path, const std::string& gridName);
    /// A grid of cells, as Mitsuba's gridvolume samples one: values[x + res[0] * (y +
    /// res[1] * z)] is cell (x, y, z), centred at index (x, y, z); trilinear between
    /// the centres, the edge cells' values held out to the faces of the grid's box
    /// [-1/2, res - 1/2] on each axis (Mitsuba's clamp), and zero outside it.
    /// Every cell is active. The values must be finite and non-negative.
    static std::unique_ptr<DensityGrid> ofCells(IndexCoord res, const std::vector<float>& values,
                                                const Transform& indexToWorld);
    ~DensityGrid();
    DensityGrid(const DensityGrid&) = delete;
    DensityGrid& operator=(const DensityGrid&) = delete;

    /// Trilinear density at a point in index space; thread-safe.
    float density(Vec3 indexPoint) const;
    /// The grid's own index-to-world map (an affine transform).
    const Transform& indexToWorld() const { return indexToWorld_; }
    /// Inclusive index bounds of the active voxels (lower > upper when none is active).
    IndexCoord activeLower() const { return lower_; }
    IndexCoord activeUpper() const { return upper_; }
    /// The largest active value in the inclusive index box [lo, hi] (0 where none).
    float maxValue(IndexCoord lo, IndexCoord hi) const;

private:
    struct Impl;
    explicit DensityGrid(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
    Transform indexToWorld_;
    IndexCoord lower_{}, upper_{};
};

/// Writes a float grid to an OpenVDB file, every given voxel active, for the smoke
/// generator and the tests: values[x + dims[0] * (y + dims[1] * z)] at index
/// (origin + (x, y, z)); zeros are left inactive unless keepZeros. voxelSize is the
/// side of a voxel in world units (the grid's linear transform), index (0,0,0) at
/// world `translation`.
void writeDensityGrid(const std::string& path, const std::string& gridName, IndexCoord origin, IndexCoord dims,
                      const std::vector<float>& values, double voxelSize, Vec3 translation, bool keepZeros = false);

}  // namespace spbpm
