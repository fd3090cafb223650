// Where a medium emits: draws points in proportion to a bound of its emitted
// radiance, for light sampling and for the forward rays that leave an emitting
// medium (lights/medium_light.h).
//
// Over a grid of radiance (an emission or temperature grid held as a sparse
// grid, media/sparse_grid.h), the pieces are the bricks: brick b, the index
// cells [8b, 8b + 8)^3 whose values its 9^3 values decide, is drawn with
// probability proportional to w_b = mean of weight(v) over those values, and
// uniformly inside. A brick whose values give weight 0 emits nothing anywhere
// (the radiance is 0 where every corner of a cell is), so every point that
// emits has a density above 0. Bricks of one shared content share w_b, so the
// density at a point needs only the brick it lies in.
//
// Over world boxes (a homogeneous medium inside its boundary shapes): each box
// drawn in proportion to its volume, uniformly inside; where boxes overlap the
// densities add.
#pragma once
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>
#include "core/distribution.h"
#include "core/transform.h"
#include "core/vector.h"
#include "media/sparse_grid.h"

namespace spbpm {

/// A point drawn where a medium may emit, with its density per unit volume.
struct EmitterPoint {
    Vec3 p;
    float pdf = 0;
};

class EmitterSampler {
public:
    EmitterSampler() = default;
    /// Over the bricks of `grid` (index space, placed by indexToWorld), each
    /// weighed by the mean of weight(value) over its values (weight >= 0).
    static EmitterSampler ofGrid(const SparseGrid& grid, const Transform& indexToWorld,
                                 const std::function<double(float)>& weight);
    /// Uniformly over the union of world boxes (overlaps counted once per box).
    static EmitterSampler ofBoxes(const std::vector<Bounds3>& boxes);

    bool empty() const { return pieces_.empty(); }
    /// A point: uPiece chooses the piece, u places it inside.
    EmitterPoint sample(Vec3 u, float uPiece) const;
    /// The density per unit volume with which sample() draws world point p.
    float pdf(Vec3 p) const;

private:
    struct Piece {
        Vec3 lower;           // index space (grid) or world (boxes)
        std::int32_t brick;   // the grid's brick; -1 for a world box
    };
    std::vector<Piece> pieces_;
    Distribution1D choice_;
    const SparseGrid* grid_ = nullptr;  // the grid the pieces are bricks of, or none
    Transform indexToWorld_, worldToIndex_;
    std::vector<float> brickDensity_;   // grid: brick -> density per unit world volume inside it
    std::vector<Bounds3> boxes_;        // world boxes
    float boxDensity_ = 0;              // world boxes: the density inside each, 1 / their total volume
};

}  // namespace spbpm
