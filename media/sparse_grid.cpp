#include "media/sparse_grid.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace spbpm {
namespace {

/// Brick coordinates from the index's first brick, 14 bits an axis (more than
/// 65536 / 8 + 2 nodes' worth), and a tag: 0, or 1 + the box whose constant
/// value fills the brick's 9^3 voxels.
constexpr int kAxisBits = 14, kTagBits = 64 - 3 * kAxisBits;
constexpr std::uint64_t kAxisMask = (std::uint64_t(1) << kAxisBits) - 1;
constexpr std::uint64_t kTagMask = (std::uint64_t(1) << kTagBits) - 1;

std::uint64_t brickKey(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t tag) {
    return ((std::uint64_t(z) << 2 * kAxisBits | std::uint64_t(y) << kAxisBits | std::uint64_t(x)) << kTagBits) | tag;
}

IndexCoord brickOfKey(std::uint64_t key) {
    const std::uint64_t b = key >> kTagBits;
    return {int(b & kAxisMask), int(b >> kAxisBits & kAxisMask), int(b >> 2 * kAxisBits & kAxisMask)};
}

/// The bricks whose 9^3 values hold a voxel of the inclusive box [lo, hi] on one
/// axis: brick b holds voxels 8b .. 8b + 8.
std::array<std::int64_t, 2> brickRange(int lo, int hi) {
    return {(std::int64_t(lo) - 1) >> SparseGrid::kBrickLog2, std::int64_t(hi) >> SparseGrid::kBrickLog2};
}

std::length_error tooLarge(const std::string& what) {
    return std::length_error(what + ", the most spbpm holds");
}

/// The bricks' values as the build makes them, in chunks that never move,
/// gathered into one array at the end a chunk at a time: the build's peak is the
/// grid and a chunk, not the one and a half grids of a growing vector's last move.
class BrickStore {
public:
    std::int32_t add(const std::vector<float>& values) {
        if (chunks_.empty() || chunks_.back().size() == kChunkBricks * SparseGrid::kBrickValues) {
            chunks_.emplace_back();
            chunks_.back().reserve(kChunkBricks * SparseGrid::kBrickValues);
        }
        chunks_.back().insert(chunks_.back().end(), values.begin(), values.end());
        return count_++;
    }
    std::int32_t count() const { return count_; }
    std::vector<float> gather() {
        std::vector<float> all;
        all.reserve(std::size_t(count_) * SparseGrid::kBrickValues);
        for (std::vector<float>& chunk : chunks_) {
            all.insert(all.end(), chunk.begin(), chunk.end());
            std::vector<float>().swap(chunk);
        }
        return all;
    }

private:
    static constexpr std::size_t kChunkBricks = 4096;  // 12 MB
    std::vector<std::vector<float>> chunks_;
    std::int32_t count_ = 0;
};

template <typename T>
void writeVector(const std::function<void(const void*, std::size_t)>& out, const std::vector<T>& v) {
    const std::uint64_t n = v.size();
    out(&n, sizeof n);
    out(v.data(), v.size() * sizeof(T));
}

template <typename T>
std::vector<T> readVector(const std::function<std::size_t(void*, std::size_t)>& in, std::uint64_t most) {
    std::uint64_t n = 0;
    if (in(&n, sizeof n) != sizeof n || n > most) throw std::runtime_error("the grid's stream is damaged");
    std::vector<T> v(n);
    if (in(v.data(), n * sizeof(T)) != n * sizeof(T)) throw std::runtime_error("the grid's stream ends too soon");
    return v;
}

}  // namespace

void SparseGrid::setLayout(IndexCoord origin, IndexCoord nodeCounts) {
    origin_ = origin;
    nodeCounts_ = nodeCounts;
    for (int a = 0; a < 3; ++a) extent_[a] = float(nodeCounts[a] * kNodeVoxels);
    nodeOf_.assign(std::size_t(nodeCounts[0]) * std::size_t(nodeCounts[1]) * std::size_t(nodeCounts[2]), kAbsent);
}

/// The bricks that touch the boxes are sorted (so that each is filled once, and
/// bricks of a node come together); a brick inside a constant box takes its
/// value without a fill.
SparseGrid SparseGrid::build(const std::vector<ActiveBox>& boxes, const BrickFiller& fill) {
    SparseGrid grid;
    if (boxes.empty()) return grid;
    if (boxes.size() >= kTagMask) throw tooLarge("the grid has more than 2^22 leaves and tiles");
    std::array<std::int64_t, 3> lo{INT64_MAX, INT64_MAX, INT64_MAX}, hi{INT64_MIN, INT64_MIN, INT64_MIN};
    std::array<std::int64_t, 3> voxelLo = lo, voxelHi = hi;
    std::int64_t touched = 0;
    for (const ActiveBox& box : boxes) {
        std::int64_t count = 1;
        for (int a = 0; a < 3; ++a) {
            const auto [b0, b1] = brickRange(box.lower[a], box.upper[a]);
            lo[a] = std::min(lo[a], b0), hi[a] = std::max(hi[a], b1);
            voxelLo[a] = std::min<std::int64_t>(voxelLo[a], box.lower[a]);
            voxelHi[a] = std::max<std::int64_t>(voxelHi[a], box.upper[a]);
            count = std::min(count * std::min(b1 - b0 + 1, kMaxBricks + 1), kMaxBricks + 1);  // (at most 2^48 before min)
        }
        touched += count;  // bricks shared by neighbouring boxes count for each: up to 8 for a leaf's
        if (touched > 8 * kMaxBricks) throw tooLarge("its active voxels and tiles touch more than 2^24 bricks of 8^3 voxels");
    }
    IndexCoord nodeLo{}, nodeCounts{};
    std::int64_t nodes = 1;
    bool fits = true;
    for (int a = 0; a < 3; ++a) {
        fits &= voxelHi[a] - voxelLo[a] < kMaxSideVoxels;
        nodeLo[a] = int(lo[a] >> kNodeLog2);
        nodeCounts[a] = int((hi[a] >> kNodeLog2) - nodeLo[a] + 1);
        nodes *= nodeCounts[a];
    }
    if (!fits || nodes > kMaxIndexNodes) {
        std::ostringstream what;
        what << "its active voxels span " << voxelHi[0] - voxelLo[0] + 1 << " x " << voxelHi[1] - voxelLo[1] + 1 << " x "
             << voxelHi[2] - voxelLo[2] + 1 << " voxels: more than 65536 on a side";
        throw tooLarge(what.str());
    }
    for (int a = 0; a < 3; ++a)  // the index's box, and every voxel a fill reads, in int
        if (std::int64_t(nodeLo[a]) * kNodeVoxels < INT_MIN || (std::int64_t(nodeLo[a]) + nodeCounts[a]) * kNodeVoxels > INT_MAX)
            throw tooLarge("its active voxels lie more than 2^31 - 2^8 voxels from index (0, 0, 0)");
    grid.setLayout({nodeLo[0] * kNodeVoxels, nodeLo[1] * kNodeVoxels, nodeLo[2] * kNodeVoxels}, nodeCounts);

    std::vector<std::uint64_t> keys;
    keys.reserve(std::size_t(touched));
    const std::int64_t firstBrick[3] = {std::int64_t(nodeLo[0]) * kNodeSide, std::int64_t(nodeLo[1]) * kNodeSide,
                                        std::int64_t(nodeLo[2]) * kNodeSide};
    for (std::size_t n = 0; n < boxes.size(); ++n) {
        const ActiveBox& box = boxes[n];
        const auto rx = brickRange(box.lower[0], box.upper[0]), ry = brickRange(box.lower[1], box.upper[1]),
                   rz = brickRange(box.lower[2], box.upper[2]);
        auto inside = [&](std::int64_t b, int a) {
            return b * kBrickSide >= box.lower[a] && b * kBrickSide + kBrickSide <= box.upper[a];
        };
        for (std::int64_t z = rz[0]; z <= rz[1]; ++z)
            for (std::int64_t y = ry[0]; y <= ry[1]; ++y)
                for (std::int64_t x = rx[0]; x <= rx[1]; ++x) {
                    const bool filled = box.constant && inside(x, 0) && inside(y, 1) && inside(z, 2);
                    keys.push_back(brickKey(x - firstBrick[0], y - firstBrick[1], z - firstBrick[2], filled ? n + 1 : 0));
                }
    }
    std::sort(keys.begin(), keys.end());  // a brick's untagged key, if any, first
    std::int64_t distinct = 0;
    for (std::size_t k = 0; k < keys.size(); ++k) distinct += k == 0 || keys[k] >> kTagBits != keys[k - 1] >> kTagBits;
    if (distinct > kMaxBricks) throw tooLarge("its active voxels and tiles touch more than 2^24 bricks of 8^3 voxels");

    std::vector<float> values(kBrickValues);
    BrickStore store;
    std::unordered_map<std::uint32_t, std::int32_t> constantBricks;  // a value's bits -> its brick
    for (std::size_t k = 0; k < keys.size(); ++k) {
        if (k > 0 && keys[k] >> kTagBits == keys[k - 1] >> kTagBits) continue;
        const IndexCoord b = brickOfKey(keys[k]);
        const std::uint64_t tag = keys[k] & kTagMask;
        if (tag == 0)
            fill({grid.origin_[0] + b[0] * kBrickSide, grid.origin_[1] + b[1] * kBrickSide, grid.origin_[2] + b[2] * kBrickSide},
                 values.data());
        else
            std::fill(values.begin(), values.end(), boxes[tag - 1].value);
        const bool constant = std::all_of(values.begin(), values.end(), [&](float v) { return v == values[0]; });
        if (constant && values[0] == 0) continue;
        std::int32_t brick = store.count();
        if (constant) {
            auto [it, added] = constantBricks.try_emplace(std::bit_cast<std::uint32_t>(values[0]), brick);
            brick = it->second;
            if (added) store.add(values);
        } else {
            store.add(values);
        }
        std::int32_t& node = grid.nodeOf_[std::size_t(b[0] >> kNodeLog2) +
                                          std::size_t(nodeCounts[0]) * (std::size_t(b[1] >> kNodeLog2) +
                                                                        std::size_t(nodeCounts[1]) * std::size_t(b[2] >> kNodeLog2))];
        if (node == kAbsent) {
            node = std::int32_t(grid.nodeCount());
            grid.brickOf_.resize(grid.brickOf_.size() + kNodeSlots, kAbsent);
        }
        grid.brickOf_[std::size_t(node) * kNodeSlots + std::size_t(slotOf(b[0] * kBrickSide, b[1] * kBrickSide, b[2] * kBrickSide))] = brick;
    }
    grid.values_ = store.gather();
    grid.brickOf_.shrink_to_fit();
    return grid;
}

float SparseGrid::voxel(IndexCoord v) const {
    std::array<std::int64_t, 3> r{};
    for (int a = 0; a < 3; ++a) {
        r[a] = std::int64_t(v[a]) - origin_[a];
        if (r[a] < 0 || r[a] >= std::int64_t(nodeCounts_[a]) * kNodeVoxels) return 0;
    }
    const int i = int(r[0]), j = int(r[1]), k = int(r[2]);
    const std::int32_t brick = brickAt(nodeAt({i >> 7, j >> 7, k >> 7}), slotOf(i, j, k));
    return brick == kAbsent ? 0 : brickValues(brick)[(i & 7) + kBrickStride * ((j & 7) + kBrickStride * (k & 7))];
}

std::size_t SparseGrid::bytes() const {
    return sizeof *this + nodeOf_.size() * sizeof(std::int32_t) + brickOf_.size() * sizeof(std::int32_t) +
           values_.size() * sizeof(float);
}

void SparseGrid::write(const std::function<void(const void*, std::size_t)>& out) const {
    out(origin_.data(), sizeof origin_);
    out(nodeCounts_.data(), sizeof nodeCounts_);
    writeVector(out, nodeOf_);
    writeVector(out, brickOf_);
    writeVector(out, values_);
}

/// Every count is checked before it is allocated, and every node and brick
/// reference against what follows, so that no lookup can leave the arrays.
SparseGrid SparseGrid::read(const std::function<std::size_t(void*, std::size_t)>& in) {
    SparseGrid grid;
    IndexCoord origin{}, counts{};
    if (in(origin.data(), sizeof origin) != sizeof origin || in(counts.data(), sizeof counts) != sizeof counts)
        throw std::runtime_error("the grid's stream ends too soon");
    std::int64_t nodes = 1;
    for (int a = 0; a < 3; ++a) {
        if (counts[a] < 0 || std::int64_t(counts[a]) * kNodeVoxels > kMaxSideVoxels + 2 * kNodeVoxels ||
            std::int64_t(origin[a]) + std::int64_t(counts[a]) * kNodeVoxels > INT_MAX)
            throw std::runtime_error("the grid's stream is damaged");
        nodes *= counts[a];
    }
    if (nodes > kMaxIndexNodes) throw std::runtime_error("the grid's stream is damaged");
    grid.setLayout(origin, counts);
    grid.nodeOf_ = readVector<std::int32_t>(in, std::uint64_t(nodes));
    grid.brickOf_ = readVector<std::int32_t>(in, std::uint64_t(nodes) * kNodeSlots);
    grid.values_ = readVector<float>(in, std::uint64_t(kMaxBricks) * kBrickValues);
    const auto refersInside = [](const std::vector<std::int32_t>& refs, std::size_t count) {
        return std::all_of(refs.begin(), refs.end(), [&](std::int32_t r) { return r == kAbsent || (r >= 0 && std::size_t(r) < count); });
    };
    if (grid.nodeOf_.size() != std::size_t(nodes) || grid.brickOf_.size() % kNodeSlots != 0 ||
        grid.values_.size() % kBrickValues != 0 || !refersInside(grid.nodeOf_, grid.nodeCount()) ||
        !refersInside(grid.brickOf_, grid.brickCount()))
        throw std::runtime_error("the grid's stream is damaged");
    return grid;
}

}  // namespace spbpm
