#include "media/emitter_sampler.h"
#include <algorithm>
#include <cmath>

namespace spbpm {

EmitterSampler EmitterSampler::ofGrid(const SparseGrid& grid, const Transform& indexToWorld,
                                      const std::function<double(float)>& weight) {
    EmitterSampler s;
    s.grid_ = &grid;
    s.indexToWorld_ = indexToWorld;
    s.worldToIndex_ = indexToWorld.inverse();
    // Each distinct brick's weight once: the mean over its 9^3 values.
    std::vector<double> brickWeight(grid.brickCount());
    for (std::size_t b = 0; b < brickWeight.size(); ++b) {
        const float* v = grid.brickValues(std::int32_t(b));
        double sum = 0;
        for (int i = 0; i < SparseGrid::kBrickValues; ++i) sum += weight(v[i]);
        brickWeight[b] = sum / SparseGrid::kBrickValues;
    }
    std::vector<double> weights;
    const IndexCoord counts = grid.nodeCounts(), origin = grid.origin();
    for (int nz = 0; nz < counts[2]; ++nz)
        for (int ny = 0; ny < counts[1]; ++ny)
            for (int nx = 0; nx < counts[0]; ++nx) {
                const std::int32_t node = grid.nodeAt({nx, ny, nz});
                if (node == SparseGrid::kAbsent) continue;
                for (int slot = 0; slot < SparseGrid::kNodeSlots; ++slot) {
                    const std::int32_t brick = grid.brickAt(node, slot);
                    if (brick == SparseGrid::kAbsent || !(brickWeight[std::size_t(brick)] > 0)) continue;
                    const int bx = slot % SparseGrid::kNodeSide, by = slot / SparseGrid::kNodeSide % SparseGrid::kNodeSide,
                              bz = slot / (SparseGrid::kNodeSide * SparseGrid::kNodeSide);
                    const Vec3 lower(float(origin[0] + nx * SparseGrid::kNodeVoxels + bx * SparseGrid::kBrickSide),
                                     float(origin[1] + ny * SparseGrid::kNodeVoxels + by * SparseGrid::kBrickSide),
                                     float(origin[2] + nz * SparseGrid::kNodeVoxels + bz * SparseGrid::kBrickSide));
                    s.pieces_.push_back({lower, brick});
                    weights.push_back(brickWeight[std::size_t(brick)]);
                }
            }
    s.choice_ = Distribution1D(weights);
    // p(x) = P(brick) / its world volume, P(brick) = w_b / sum of w over the pieces.
    const double brickVolume = std::pow(double(SparseGrid::kBrickSide), 3) * std::abs(indexToWorld.determinant3());
    s.brickDensity_.resize(brickWeight.size());
    for (std::size_t b = 0; b < brickWeight.size(); ++b)
        s.brickDensity_[b] = s.choice_.total() > 0 ? float(brickWeight[b] / (s.choice_.total() * brickVolume)) : 0.0f;
    return s;
}

EmitterSampler EmitterSampler::ofBoxes(const std::vector<Bounds3>& boxes) {
    EmitterSampler s;
    std::vector<double> volumes;
    for (const Bounds3& box : boxes) {
        const Vec3 d = box.diagonal();
        const double volume = double(d.x) * d.y * d.z;
        if (box.empty() || !(volume > 0) || !std::isfinite(volume)) continue;
        s.pieces_.push_back({box.lower, -1});
        s.boxes_.push_back(box);
        volumes.push_back(volume);
    }
    s.choice_ = Distribution1D(volumes);
    // Each box drawn with probability V_i / V, uniformly inside: density 1 / V in each.
    s.boxDensity_ = float(1 / s.choice_.total());
    return s;
}

EmitterPoint EmitterSampler::sample(Vec3 f, float uPiece) const {
    const std::size_t i = choice_.sample(uPiece);
    const Piece& piece = pieces_[i];
    if (piece.brick < 0) {
        const Bounds3& box = boxes_[i];
        const Vec3 d = box.diagonal();
        const Vec3 p = box.lower + Vec3(d.x * f.x, d.y * f.y, d.z * f.z);
        return {p, pdf(p)};
    }
    // Inside the brick's cells [lower, lower + 8) on each axis, where lower + f 8
    // may round up to the face.
    const Vec3 q = piece.lower + f * float(SparseGrid::kBrickSide), upper = piece.lower + Vec3(float(SparseGrid::kBrickSide));
    const Vec3 inside(std::min(q.x, std::nextafter(upper.x, 0.0f)), std::min(q.y, std::nextafter(upper.y, 0.0f)),
                      std::min(q.z, std::nextafter(upper.z, 0.0f)));
    // The density it was drawn with: pdf(p) may read a neighbour where p rounds across a face.
    return {indexToWorld_.point(inside), brickDensity_[std::size_t(piece.brick)]};
}

float EmitterSampler::pdf(Vec3 p) const {
    if (grid_) {
        const std::int32_t brick = grid_->brickIdAt(worldToIndex_.point(p));
        return brick == SparseGrid::kAbsent ? 0.0f : brickDensity_[std::size_t(brick)];
    }
    float density = 0;
    for (const Bounds3& b : boxes_)
        if (p.x >= b.lower.x && p.y >= b.lower.y && p.z >= b.lower.z && p.x < b.upper.x && p.y < b.upper.y && p.z < b.upper.z)
            density += boxDensity_;
    return density;
}

}  // namespace spbpm
