#include "media/majorant.h"
#include <cmath>

namespace spbpm {

MajorantGrid::MajorantGrid(const Transform& worldToLocal, Vec3 lower, float cellSize, std::array<int, 3> resolution,
                           std::vector<float> mu)
    : worldToLocal_(worldToLocal), lower_(lower), cellSize_(cellSize), resolution_(resolution), mu_(std::move(mu)) {}

MajorantIterator::MajorantIterator(float mu, float tMax) : mu_(mu), t_(0), tEnd_(tMax) {}

/// Clips the ray to the grid's box (slab test in local space, where t keeps its
/// meaning since the map is affine), then sets up the DDA at the entry point.
MajorantIterator::MajorantIterator(const MajorantGrid& grid, Vec3 o, Vec3 d, float tMax) : grid_(&grid) {
    Vec3 lo = grid.worldToLocal().point(o), ld = grid.worldToLocal().vector(d);
    Vec3 origin = (lo - grid.lower()) / grid.cellSize();  // in cells
    Vec3 dir = ld / grid.cellSize();
    float t0 = 0, t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        float n = float(grid.resolution()[a]);
        if (dir[a] == 0) {
            if (origin[a] < 0 || origin[a] >= n) t1 = -1;  // parallel and outside
            continue;
        }
        float ta = -origin[a] / dir[a], tb = (n - origin[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    t_ = t0;
    tEnd_ = t1;
    if (!(t0 < t1)) return;
    Vec3 entry = origin + dir * t0;
    for (int a = 0; a < 3; ++a) {
        int n = grid.resolution()[a];
        cell_[a] = std::clamp(int(std::floor(entry[a])), 0, n - 1);
        if (dir[a] > 0) {
            step_[a] = 1;
            tNext_[a] = t0 + (float(cell_[a] + 1) - entry[a]) / dir[a];
            tDelta_[a] = 1 / dir[a];
        } else if (dir[a] < 0) {
            step_[a] = -1;
            tNext_[a] = t0 + (float(cell_[a]) - entry[a]) / dir[a];
            tDelta_[a] = -1 / dir[a];
        } else {
            step_[a] = 0;
            tNext_[a] = INFINITY;
            tDelta_[a] = INFINITY;
        }
    }
}

bool MajorantIterator::next(MajorantPiece& piece) {
    if (!(t_ < tEnd_)) return false;
    if (!grid_) {
        piece = {t_, tEnd_, mu_};
        t_ = tEnd_;
        return true;
    }
    int axis = tNext_[0] < tNext_[1] ? (tNext_[0] < tNext_[2] ? 0 : 2) : (tNext_[1] < tNext_[2] ? 1 : 2);
    float t1 = std::min(tNext_[axis], tEnd_);
    piece = {t_, t1, grid_->mu(cell_[0], cell_[1], cell_[2])};
    t_ = t1;
    cell_[axis] += step_[axis];
    tNext_[axis] += tDelta_[axis];
    if (cell_[axis] < 0 || cell_[axis] >= grid_->resolution()[axis]) tEnd_ = t_;  // left the grid
    return true;
}

}  // namespace spbpm
