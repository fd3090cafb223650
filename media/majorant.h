// Majorants for delta and ratio tracking: along a ray, a sequence of pieces
// [t0, t1) on each of which mu >= max over channels of sigma_t(x). A homogeneous
// medium is one piece. A grid medium walks the hierarchy of its sparse grid
// (media/sparse_grid.h) with nested 3D DDAs (Amanatides and Woo 1987): nodes of
// 128^3 voxels, their bricks of 8^3, and, where a brick is refined, its cells of
// one voxel. An absent node or brick costs one step and no collision; the
// majorant stays tight where it matters: a ray through the empty part of a
// brick that a dense wisp touches takes (bound x length) null collisions, so a
// brick is refined where that would be many.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include "core/transform.h"
#include "core/vector.h"
#include "media/sparse_grid.h"

namespace spbpm {

struct MajorantPiece {
    float t0 = 0, t1 = 0;  // distances along the ray
    float mu = 0;          // the majorant on [t0, t1)
};

/// Bounds of the extinction sigma_t = sigmaPerDensity * density over the cells
/// of a sparse grid's nodes, bricks and (refined bricks') voxel cells. Trilinear
/// interpolation is a convex combination of the values it reads, so the
/// largest of them bounds it: a brick's bound is the largest of its 9^3 values,
/// a voxel cell's the largest of its 8 corners, a node's the largest brick bound.
class MajorantTree {
public:
    /// The expected null collisions, on one crossing of a brick, that its
    /// bound's excess over the mean of its cells' bounds may cost before the
    /// brick is refined: a collision's density lookup costs as much as some
    /// ten DDA steps, and a refined crossing takes about 16.
    static constexpr float kRefineAtNullCollisions = 1.0f;

    MajorantTree() = default;
    /// readLower, readUpper: the box of index space where the density is read
    /// (zero outside it); voxelLength: a voxel's side in world units, for the
    /// refinement rule.
    MajorantTree(const SparseGrid& grid, const Transform& worldToIndex, Vec3 readLower, Vec3 readUpper,
                 float sigmaPerDensity, float voxelLength);

    const SparseGrid& grid() const { return *grid_; }
    const Transform& worldToIndex() const { return worldToIndex_; }
    Vec3 readLower() const { return readLower_; }
    Vec3 readUpper() const { return readUpper_; }

    /// A cell's bound, and the node or brick whose cells refine it (kAbsent where it is not refined).
    struct Cell {
        float mu;
        std::int32_t refinedBy;
    };
    Cell node(IndexCoord n) const {
        const std::int32_t id = grid_->nodeAt(n);
        return id == SparseGrid::kAbsent ? Cell{0, SparseGrid::kAbsent} : Cell{nodeMu_[size_t(id)], nodeRefined_[size_t(id)] ? id : SparseGrid::kAbsent};
    }
    Cell brick(std::int32_t node, int slot) const {
        const std::int32_t id = grid_->brickAt(node, slot);
        return id == SparseGrid::kAbsent ? Cell{0, SparseGrid::kAbsent}
                                         : Cell{brickMu_[size_t(id)], cellsOf_[size_t(id)] == SparseGrid::kAbsent ? SparseGrid::kAbsent : id};
    }
    /// The bound of voxel cell `cell` (x + 8 (y + 8 z)) of a refined brick.
    float voxelCell(std::int32_t brick, int cell) const {
        return cellMu_[size_t(cellsOf_[size_t(brick)]) * kCellsPerBrick + size_t(cell)];
    }
    std::size_t refinedBricks() const { return cellMu_.size() / kCellsPerBrick; }

private:
    static constexpr int kCellsPerBrick = 8 * 8 * 8;
    const SparseGrid* grid_ = nullptr;
    Transform worldToIndex_;
    Vec3 readLower_, readUpper_;
    std::vector<float> nodeMu_;
    std::vector<std::uint8_t> nodeRefined_;
    std::vector<float> brickMu_;
    std::vector<std::int32_t> cellsOf_;  // brick -> its refined cells' block in cellMu_, or kAbsent
    std::vector<float> cellMu_;
};

/// The majorant pieces of one ray o + t d (d unit length, t in [0, tMax)), in
/// order. Pieces of zero majorant are left out: where none is, there is no medium.
class MajorantIterator {
public:
    /// One piece of constant majorant mu over [0, tMax).
    MajorantIterator(float mu, float tMax);
    /// The cells of `tree` that the ray crosses inside its read box.
    MajorantIterator(const MajorantTree& tree, Vec3 o, Vec3 d, float tMax);

    /// The next piece; false once the ray has left the medium or reached tMax.
    bool next(MajorantPiece& piece);

private:
    /// One DDA over the cells of one level inside one cell of the level above.
    struct Walk {
        IndexCoord cell, lower, upper;  // the cell, and the range of cells [lower, upper) it may take
        std::array<float, 3> tNext;     // where the ray leaves the cell on each axis
        float tEnd;                     // where this walk ends
        std::int32_t within;            // the node or brick whose cells these are
    };
    void start(int level, float t0, float t1, IndexCoord lower, IndexCoord upper, std::int32_t within);
    /// Leaves the current cell of the deepest walk: t_ moves to its far side.
    void step();

    const MajorantTree* tree_ = nullptr;
    float mu_ = 0;  // the constant majorant, without a tree
    float t_ = 0, tEnd_ = 0;
    Vec3 o_, d_;    // the ray in index space, from the grid's origin
    IndexCoord dirStep_{};
    int depth_ = -1;
    std::array<Walk, 3> walk_{};
};

}  // namespace spbpm
