// A sparse grid of scalar voxel values for trilinear lookups, its memory in
// proportion to the voxels that are not zero, not to their bounding box.
//
// Voxel v (integer index coordinates) lies in brick v >> 3, brick b in node
// b >> 4: a brick is 8^3 voxels, a node 16^3 bricks (128^3 voxels), as the two
// lower levels of an OpenVDB tree. A flat index of nodes over the bounding box
// gives each node's slot table; a slot gives its brick. A brick holds 9^3
// values: its own 8^3 voxels and, as an apron, the first layer of its +x, +y
// and +z neighbours, so that trilinear interpolation anywhere in the brick's
// cells [8b, 8b + 8) reads one brick. Bricks whose 9^3 values are all 0 are
// absent (read as 0), bricks of one constant value share one copy, and a node
// none of whose bricks is present is absent.
//
// Nothing is written after build() or read(), so lookups are thread-safe.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>
#include "core/vector.h"

namespace spbpm {

using IndexCoord = std::array<int, 3>;

class SparseGrid {
public:
    static constexpr int kBrickLog2 = 3, kBrickSide = 8, kBrickStride = 9, kBrickValues = 9 * 9 * 9;
    static constexpr int kNodeLog2 = 4, kNodeSide = 16, kNodeSlots = 16 * 16 * 16;  // bricks
    static constexpr int kNodeVoxels = kNodeSide * kBrickSide;
    static constexpr std::int32_t kAbsent = -1;
    /// The most voxels the bounding box may span on an axis, and the most nodes
    /// its index may hold (64 MiB of it).
    static constexpr std::int64_t kMaxSideVoxels = std::int64_t(1) << 16, kMaxIndexNodes = std::int64_t(1) << 24;
    /// The most bricks the active boxes may touch (8.6e9 voxels), each counted once.
    static constexpr std::int64_t kMaxBricks = std::int64_t(1) << 24;

    /// An inclusive box of voxels that holds non-zero values (a leaf's active
    /// voxels), or one constant value in each of its voxels (an active tile).
    struct ActiveBox {
        IndexCoord lower, upper;
        bool constant = false;
        float value = 0;
    };
    /// Fills the 9^3 values of the brick whose first voxel is `brickLower`:
    /// values[x + 9 (y + 9 z)] is voxel brickLower + (x, y, z).
    using BrickFiller = std::function<void(IndexCoord brickLower, float* values)>;

    SparseGrid() = default;
    /// The grid of the voxels that `boxes` hold (every other voxel is 0): the
    /// bricks that touch them, filled by `fill` where not inside one constant
    /// box. Throws std::length_error, saying why, where the boxes span more
    /// than kMaxSideVoxels or touch more than kMaxBricks.
    static SparseGrid build(const std::vector<ActiveBox>& boxes, const BrickFiller& fill);

    /// Trilinear interpolation at a point in index space (voxel centres at
    /// integers); 0 outside the bricks (and for NaN).
    float interpolate(Vec3 p) const {
        const float x = p.x - float(origin_[0]), y = p.y - float(origin_[1]), z = p.z - float(origin_[2]);
        if (!(x >= 0 && y >= 0 && z >= 0 && x < extent_[0] && y < extent_[1] && z < extent_[2])) return 0;
        const int i = int(x), j = int(y), k = int(z);  // non-negative: truncation is floor
        const std::int32_t brick = brickAt(nodeAt({i >> 7, j >> 7, k >> 7}), slotOf(i, j, k));
        if (brick == kAbsent) return 0;
        const float* v = brickValues(brick) + (i & 7) + kBrickStride * ((j & 7) + kBrickStride * (k & 7));
        // The fractions from p itself, not from x: x lost bits to the origin's offset.
        const float fx = p.x - float(i + origin_[0]), fy = p.y - float(j + origin_[1]), fz = p.z - float(k + origin_[2]);
        constexpr int sy = kBrickStride, sz = kBrickStride * kBrickStride;
        auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
        const float v00 = lerp(v[0], v[1], fx), v10 = lerp(v[sy], v[sy + 1], fx);
        const float v01 = lerp(v[sz], v[sz + 1], fx), v11 = lerp(v[sz + sy], v[sz + sy + 1], fx);
        return lerp(lerp(v00, v10, fy), lerp(v01, v11, fy), fz);
    }
    /// The value of voxel v (0 where it is in no brick).
    float voxel(IndexCoord v) const;
    /// The brick whose cells hold index point p (what interpolate(p) reads), or kAbsent.
    std::int32_t brickIdAt(Vec3 p) const {
        const float x = p.x - float(origin_[0]), y = p.y - float(origin_[1]), z = p.z - float(origin_[2]);
        if (!(x >= 0 && y >= 0 && z >= 0 && x < extent_[0] && y < extent_[1] && z < extent_[2])) return kAbsent;
        const int i = int(x), j = int(y), k = int(z);
        return brickAt(nodeAt({i >> 7, j >> 7, k >> 7}), slotOf(i, j, k));
    }

    // The index, for walks over it (media/majorant). Node and slot coordinates
    // count from the index's origin, the first voxel of node (0, 0, 0).
    IndexCoord origin() const { return origin_; }
    IndexCoord nodeCounts() const { return nodeCounts_; }
    /// The node at node coordinate n (inside nodeCounts()), or kAbsent.
    std::int32_t nodeAt(IndexCoord n) const {
        return nodeOf_[std::size_t(n[0]) + std::size_t(nodeCounts_[0]) * (std::size_t(n[1]) + std::size_t(nodeCounts_[1]) * std::size_t(n[2]))];
    }
    /// The slot of the brick holding voxel (i, j, k) (from the origin) in its node.
    static int slotOf(int i, int j, int k) {
        return ((i >> 3) & 15) + kNodeSide * (((j >> 3) & 15) + kNodeSide * ((k >> 3) & 15));
    }
    /// The brick in slot `slot` of `node`, or kAbsent (also for an absent node).
    std::int32_t brickAt(std::int32_t node, int slot) const {
        return node == kAbsent ? kAbsent : brickOf_[std::size_t(node) * kNodeSlots + std::size_t(slot)];
    }
    const float* brickValues(std::int32_t brick) const { return values_.data() + std::size_t(brick) * kBrickValues; }
    std::size_t nodeCount() const { return brickOf_.size() / kNodeSlots; }
    std::size_t brickCount() const { return values_.size() / kBrickValues; }
    /// The memory the grid holds, in bytes.
    std::size_t bytes() const;

    /// Writes the grid as bytes, for read() in another process.
    void write(const std::function<void(const void*, std::size_t)>& out) const;
    /// A grid that write() wrote: `in` reads up to n bytes and returns how many
    /// it read. Throws std::runtime_error on a short or inconsistent stream.
    static SparseGrid read(const std::function<std::size_t(void*, std::size_t)>& in);

private:
    IndexCoord origin_{0, 0, 0}, nodeCounts_{0, 0, 0};
    std::array<float, 3> extent_{0, 0, 0};  // nodeCounts * 128: the index's box, from the origin
    std::vector<std::int32_t> nodeOf_;      // node coordinate -> node, or kAbsent
    std::vector<std::int32_t> brickOf_;     // node * kNodeSlots + slot -> brick, or kAbsent
    std::vector<float> values_;             // brick * kBrickValues + x + 9 (y + 9 z)

    void setLayout(IndexCoord origin, IndexCoord nodeCounts);
};

}  // namespace spbpm
