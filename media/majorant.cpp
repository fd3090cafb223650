#include "media/majorant.h"
#include <algorithm>
#include <cfloat>
#include <cmath>

namespace spbpm {
namespace {

/// The side of a cell at each level of the walk, in voxels: node, brick, voxel cell.
constexpr int kCellSide[3] = {SparseGrid::kNodeVoxels, SparseGrid::kBrickSide, 1};
/// Cells of the next level on a side of one cell of this level.
constexpr int kChildren[2] = {SparseGrid::kNodeSide, SparseGrid::kBrickSide};

/// The largest of the 8 corners of each voxel cell of a brick, cell x + 8 (y + 8 z).
std::array<float, 512> voxelCellMaxima(const float* v) {
    std::array<float, 512> cells{};
    constexpr int sy = SparseGrid::kBrickStride, sz = sy * sy;
    for (int z = 0; z < 8; ++z)
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                const float* c = v + x + sy * y + sz * z;
                cells[size_t(x + 8 * (y + 8 * z))] = std::max({c[0], c[1], c[sy], c[sy + 1], c[sz], c[sz + 1], c[sz + sy], c[sz + sy + 1]});
            }
    return cells;
}

int shortestAxis(const std::array<float, 3>& t) {
    return t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
}

}  // namespace

/// A brick is refined where, crossing it (8 voxels), the excess of its bound
/// over its cells' mean bound takes kRefineAtNullCollisions null collisions. A
/// node is refined unless all its bricks are present, unrefined and of one bound.
MajorantTree::MajorantTree(const SparseGrid& grid, const Transform& worldToIndex, Vec3 readLower, Vec3 readUpper,
                           float sigmaPerDensity, float voxelLength)
    : grid_(&grid), worldToIndex_(worldToIndex), readLower_(readLower), readUpper_(readUpper) {
    const std::size_t bricks = grid.brickCount();
    brickMu_.resize(bricks);
    cellsOf_.assign(bricks, SparseGrid::kAbsent);
    for (std::size_t b = 0; b < bricks; ++b) {
        const float* values = grid.brickValues(std::int32_t(b));
        brickMu_[b] = sigmaPerDensity * *std::max_element(values, values + SparseGrid::kBrickValues);
        const std::array<float, 512> cells = voxelCellMaxima(values);
        double mean = 0;
        for (float c : cells) mean += c;
        mean *= sigmaPerDensity / 512.0;
        if ((brickMu_[b] - mean) * SparseGrid::kBrickSide * voxelLength < kRefineAtNullCollisions) continue;
        cellsOf_[b] = std::int32_t(refinedBricks());
        for (float c : cells) cellMu_.push_back(sigmaPerDensity * c);
    }
    const std::size_t nodes = grid.nodeCount();
    nodeMu_.assign(nodes, 0);
    nodeRefined_.assign(nodes, 0);
    for (std::size_t n = 0; n < nodes; ++n) {
        float lowest = INFINITY;
        for (int slot = 0; slot < SparseGrid::kNodeSlots; ++slot) {
            const Cell c = brick(std::int32_t(n), slot);
            nodeMu_[n] = std::max(nodeMu_[n], c.mu);
            lowest = std::min(lowest, c.mu);
            nodeRefined_[n] |= c.refinedBy != SparseGrid::kAbsent;
        }
        nodeRefined_[n] |= lowest < nodeMu_[n];
    }
}

MajorantIterator::MajorantIterator(float mu, float tMax) : mu_(mu), t_(0), tEnd_(tMax) {}

/// Clips the ray to the read box (slab test in index space, where t keeps its
/// meaning since the map is affine), then starts the walk over the nodes.
MajorantIterator::MajorantIterator(const MajorantTree& tree, Vec3 o, Vec3 d, float tMax) : tree_(&tree) {
    const SparseGrid& grid = tree.grid();
    const IndexCoord origin = grid.origin(), nodes = grid.nodeCounts();
    const Vec3 originF{float(origin[0]), float(origin[1]), float(origin[2])};
    o_ = tree.worldToIndex().point(o) - originF;
    d_ = tree.worldToIndex().vector(d);
    const Vec3 lower = tree.readLower() - originF, upper = tree.readUpper() - originF;
    float t0 = 0, t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        float lo = std::max(lower[a], 0.0f), hi = std::min(upper[a], float(nodes[a] * SparseGrid::kNodeVoxels));
        if (!(lo < hi)) t1 = -1;  // an empty box: no piece
        // Widened by a few ulps: o_ is relative to the origin, the density reads
        // absolute index coordinates, and their roundings differ at the box's
        // faces. (The bounds hold past them: a grid of cells holds its edge
        // values one voxel beyond its faces, and clamping keeps the cells in range.)
        const float pad = 8 * FLT_EPSILON * std::max({1.0f, std::abs(lo), std::abs(hi)});
        lo -= pad, hi += pad;
        dirStep_[a] = d_[a] > 0 ? 1 : d_[a] < 0 ? -1 : 0;
        if (d_[a] == 0) {
            if (!(o_[a] >= lo && o_[a] < hi)) t1 = -1;  // parallel and outside
            continue;
        }
        float ta = (lo - o_[a]) / d_[a], tb = (hi - o_[a]) / d_[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    if (!(t0 < t1)) return;  // depth_ stays -1: no piece
    t_ = t0;
    start(0, t0, t1, {0, 0, 0}, nodes, SparseGrid::kAbsent);
}

/// The entry cell is found from the entry point, held to the walk's range
/// (rounding may put it a hair outside); each tNext is computed from the cell's
/// face, not accumulated, so that no error builds up along the walk.
void MajorantIterator::start(int level, float t0, float t1, IndexCoord lower, IndexCoord upper, std::int32_t within) {
    Walk& w = walk_[size_t(level)];
    const float side = float(kCellSide[level]);
    const Vec3 entry = o_ + d_ * t0;
    for (int a = 0; a < 3; ++a) {
        w.cell[a] = std::clamp(int(std::floor(entry[a] / side)), lower[a], upper[a] - 1);
        const int face = w.cell[a] + (dirStep_[a] > 0);
        w.tNext[a] = dirStep_[a] == 0 ? INFINITY : (float(face) * side - o_[a]) / d_[a];
    }
    w.lower = lower;
    w.upper = upper;
    w.tEnd = t1;
    w.within = within;
    depth_ = level;
}

void MajorantIterator::step() {
    Walk& w = walk_[size_t(depth_)];
    const int a = shortestAxis(w.tNext);
    t_ = std::max(t_, std::min(w.tNext[a], w.tEnd));
    w.cell[a] += dirStep_[a];
    if (w.cell[a] < w.lower[a] || w.cell[a] >= w.upper[a]) {
        w.tEnd = t_;  // left the cell above
        return;
    }
    const int face = w.cell[a] + (dirStep_[a] > 0);
    w.tNext[a] = (float(face) * float(kCellSide[depth_]) - o_[a]) / d_[a];
}

bool MajorantIterator::next(MajorantPiece& piece) {
    if (!tree_) {
        if (!(t_ < tEnd_)) return false;
        piece = {t_, tEnd_, mu_};
        t_ = tEnd_;
        return true;
    }
    while (depth_ >= 0) {
        Walk& w = walk_[size_t(depth_)];
        if (!(t_ < w.tEnd)) {
            if (--depth_ >= 0) step();  // this walk's cell of the level above is done
            continue;
        }
        MajorantTree::Cell cell{};
        if (depth_ == 0) {
            cell = tree_->node(w.cell);
        } else {
            const int n = kChildren[depth_ - 1];
            const int x = w.cell[0] - w.lower[0], y = w.cell[1] - w.lower[1], z = w.cell[2] - w.lower[2];
            cell = depth_ == 1 ? tree_->brick(w.within, x + n * (y + n * z))
                               : MajorantTree::Cell{tree_->voxelCell(w.within, x + n * (y + n * z)), SparseGrid::kAbsent};
        }
        const float t0 = t_, t1 = std::max(t_, std::min(w.tNext[size_t(shortestAxis(w.tNext))], w.tEnd));
        if (cell.refinedBy != SparseGrid::kAbsent) {
            const int n = kChildren[depth_];
            const IndexCoord lower{w.cell[0] * n, w.cell[1] * n, w.cell[2] * n};
            start(depth_ + 1, t0, t1, lower, {lower[0] + n, lower[1] + n, lower[2] + n}, cell.refinedBy);
            continue;
        }
        step();
        if (cell.mu > 0 && t1 > t0) {
            piece = {t0, t1, cell.mu};
            return true;
        }
    }
    return false;
}

}  // namespace spbpm
