// A scalar density grid read from an OpenVDB file, sampled as the scene format
// says: trilinear in index space with voxel centres at integer index coordinates
// (OpenVDB's box sampler), and zero outside the grid's active voxels; or a grid
// of cells from a Mitsuba .vol file (ofCells). Either is held as a sparse grid
// (media/sparse_grid.h), its memory in proportion to the active voxels.
// OpenVDB's headers stay in density_grid.cpp; this header is all the rest of
// spbpm sees.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "core/transform.h"
#include "core/vector.h"
#include "media/sparse_grid.h"

namespace spbpm {

class DensityGrid {
public:
    /// Reads the float grid `gridName` of an OpenVDB file. Throws std::runtime_error
    /// with a message "PATH: grid 'NAME': reason" when the file cannot be read, holds
    /// no float grid of that name, has a non-affine transform, holds a negative,
    /// NaN or infinite value (the message names the voxel's index coordinate), or
    /// spans more than a sparse grid holds.
    static std::unique_ptr<DensityGrid> load(const std::string& path, const std::string& gridName);
    /// One float grid to read from a file, and the values its voxels may hold:
    /// finite, in [0, largest] (the message calls them `values`). With colour, a
    /// grid of vec3s values is read too, each component held as a grid.
    struct Request {
        std::string name;
        float largest = INFINITY;
        std::string values = "densities";
        bool colour = false;
    };
    /// What a grid read holds: a float grid's values (kScalar), one component of
    /// a vec3 grid (0, 1, 2), or their Rec.709 luminance (kLuminance).
    static constexpr int kScalar = -1, kLuminance = 3;
    int channel() const { return channel_; }
    /// The grids of `requests` from one OpenVDB file, read once, in order: one
    /// for each float grid, and for a vec3 grid (colour requests only) its
    /// channels 0, 1, 2 and kLuminance; throws as load does, naming the grid at fault.
    static std::vector<std::unique_ptr<DensityGrid>> loadAll(const std::string& path, const std::vector<Request>& requests);
    /// A grid of cells, as Mitsuba's gridvolume samples one: values[x + res[0] * (y +
    /// res[1] * z)] is cell (x, y, z), centred at index (x, y, z); trilinear between
    /// the centres, the edge cells' values held out to the faces of the grid's box
    /// [-1/2, res - 1/2] on each axis (Mitsuba's clamp), and zero outside it.
    /// Every cell is active. The values must be finite and non-negative.
    static std::unique_ptr<DensityGrid> ofCells(IndexCoord res, const std::vector<float>& values,
                                                const Transform& indexToWorld);
    DensityGrid(const DensityGrid&) = delete;
    DensityGrid& operator=(const DensityGrid&) = delete;

    /// Trilinear density at a point in index space; thread-safe.
    float density(Vec3 indexPoint) const {
        const Vec3& p = indexPoint;  // (written so that NaN fails too)
        if (!(p.x >= readLower_.x && p.y >= readLower_.y && p.z >= readLower_.z && p.x < readUpper_.x &&
              p.y < readUpper_.y && p.z < readUpper_.z))
            return 0;
        return voxels_.interpolate(p);
    }
    /// The grid's own index-to-world map (an affine transform).
    const Transform& indexToWorld() const { return indexToWorld_; }
    /// Inclusive index bounds of the active voxels (lower > upper when none is active).
    IndexCoord activeLower() const { return lower_; }
    IndexCoord activeUpper() const { return upper_; }
    /// How many voxels are active (those of active tiles included).
    std::uint64_t activeVoxels() const { return activeVoxels_; }
    /// The voxels, and the box of index space where they are read (the density is
    /// zero outside it: everywhere for an OpenVDB grid, the faces of a grid of cells).
    const SparseGrid& voxels() const { return voxels_; }
    Vec3 readLower() const { return readLower_; }
    Vec3 readUpper() const { return readUpper_; }

private:
    DensityGrid() = default;
    SparseGrid voxels_;
    Vec3 readLower_{-INFINITY, -INFINITY, -INFINITY}, readUpper_{INFINITY, INFINITY, INFINITY};
    Transform indexToWorld_;
    IndexCoord lower_{0, 0, 0}, upper_{-1, -1, -1};
    std::uint64_t activeVoxels_ = 0;
    int channel_ = kScalar;
};

/// Writes a float grid to an OpenVDB file, every given voxel active, for the smoke
/// generator and the tests: values[x + dims[0] * (y + dims[1] * z)] at index
/// (origin + (x, y, z)); zeros are left inactive unless keepZeros. voxelSize is the
/// side of a voxel in world units (the grid's linear transform), index (0,0,0) at
/// world `translation`.
void writeDensityGrid(const std::string& path, const std::string& gridName, IndexCoord origin, IndexCoord dims,
                      const std::vector<float>& values, double voxelSize, Vec3 translation, bool keepZeros = false);

/// Sets voxel v active with a value.
using VoxelSetter = std::function<void(IndexCoord v, float value)>;
/// Sets voxel v of a vec3 grid active with a value.
using ColourVoxelSetter = std::function<void(IndexCoord v, Vec3 value)>;
/// A float grid to write: its name, what sets its voxels, and its placement
/// (voxelSize and translation as for writeDensityGrid); or, with generateColour,
/// a vec3 grid that it sets.
struct GridToWrite {
    std::string name;
    std::function<void(const VoxelSetter&)> generate;
    double voxelSize;
    Vec3 translation;
    std::function<void(const ColourVoxelSetter&)> generateColour = {};
};
/// Writes float grids to one OpenVDB file, each of the voxels that its `generate`
/// sets (through the setter it is given; every other voxel inactive), constant
/// blocks of 8^3 as tiles, for grids too large to pass as a dense block.
/// Returns the number of active voxels of each.
std::vector<std::uint64_t> writeSparseDensityGrids(const std::string& path, const std::vector<GridToWrite>& grids);

}  // namespace spbpm
