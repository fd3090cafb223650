// Majorants for delta and ratio tracking: along a ray, a sequence of pieces
// [t0, t1) on each of which mu >= max over channels of sigma_t(x). A homogeneous
// medium is one piece; a grid medium walks a coarse grid of local maxima with a
// 3D DDA (Amanatides and Woo 1987), so the majorant stays tight: an empty region
// beside a dense wisp costs one step per coarse cell, not collisions at the
// wisp's density.
#pragma once
#include <array>
#include <vector>
#include "core/transform.h"
#include "core/vector.h"

namespace spbpm {

struct MajorantPiece {
    float t0 = 0, t1 = 0;  // distances along the ray
    float mu = 0;          // the majorant on [t0, t1)
};

/// Local maxima of the extinction over boxes of cells: cell (i, j, k) bounds the
/// extinction over the box [lower + (i, j, k) * cellSize, lower + (i+1, j+1, k+1) * cellSize)
/// of the grid's local space.
class MajorantGrid {
public:
    MajorantGrid() = default;
    /// worldToLocal maps world points into the local space of the cells.
    MajorantGrid(const Transform& worldToLocal, Vec3 lower, float cellSize, std::array<int, 3> resolution,
                 std::vector<float> mu);

    const Transform& worldToLocal() const { return worldToLocal_; }
    Vec3 lower() const { return lower_; }
    float cellSize() const { return cellSize_; }
    std::array<int, 3> resolution() const { return resolution_; }
    float mu(int x, int y, int z) const { return mu_[size_t(x) + size_t(resolution_[0]) * (size_t(y) + size_t(resolution_[1]) * size_t(z))]; }

private:
    Transform worldToLocal_;
    Vec3 lower_;
    float cellSize_ = 1;
    std::array<int, 3> resolution_{0, 0, 0};
    std::vector<float> mu_;
};

/// The majorant pieces of one ray o + t d (d unit length, t in [0, tMax)), in order.
class MajorantIterator {
public:
    /// One piece of constant majorant mu over [0, tMax).
    MajorantIterator(float mu, float tMax);
    /// The coarse cells of `grid` that the ray crosses (none outside the grid).
    MajorantIterator(const MajorantGrid& grid, Vec3 o, Vec3 d, float tMax);

    /// The next piece; false once the ray has left the medium or reached tMax.
    bool next(MajorantPiece& piece);

private:
    const MajorantGrid* grid_ = nullptr;
    float mu_ = 0;          // the constant majorant, without a grid
    float t_ = 0, tEnd_ = 0;
    // DDA state, in cell units of the grid's local space.
    std::array<int, 3> cell_{}, step_{};
    std::array<float, 3> tNext_{}, tDelta_{};
};

}  // namespace spbpm
