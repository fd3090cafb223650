// spbpm-make-smoke OUT.vdb [--seed N]: writes the procedural smoke cloud of
// scenes/smoke/ as a float grid named `density` (values in [0, 1], voxel size 0.02,
// voxel centres filling the box [-0.7, 0.7] x [-0.15, 0.65] x [-0.7, 0.7]).
//
//   density(p) = clamp(puffs(p + warp(p)) + wisps * fbm(p), 0, 1) * window(p)
//
// puffs is a union of spheres (1 at a sphere's centre, 0 on its surface, negative
// outside), so the noise raises wisps only near the cloud's surface; warp is a
// noise displacement that roughens the spheres; window falls smoothly to exactly
// 0 on the box's faces, so every edge voxel is 0 (inactive). The noise is gradient
// noise over a hashed integer lattice, so the same seed gives the same file.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include "media/density_grid.h"
#include "media/tools/noise.h"

using namespace spbpm::noise;

namespace {

constexpr double kVoxelSize = 0.02;
constexpr spbpm::IndexCoord kDims = {71, 41, 71};
constexpr std::array<double, 3> kBoxLower = {-0.7, -0.15, -0.7};

struct Puff {
    P3 centre;
    double radius;
};


/// A central puff and a ring of smaller ones around it, placed by the seed: centres
/// within (0.35, 0.1, 0.35) of (0, 0.25, 0), radii in [0.18, 0.28], all inside the box.
std::vector<Puff> makePuffs(std::uint64_t seed) {
    std::vector<Puff> puffs = {{{0, 0.25, 0}, 0.36}};
    for (std::uint64_t n = 0; n < 9; ++n) {
        const double angle = 2 * std::numbers::pi * (double(n) + 0.6 * uniform(seed, 4 * n)) / 9;
        const double reach = 0.2 + 0.15 * uniform(seed, 4 * n + 1);
        const double height = 0.25 + 0.1 * (2 * uniform(seed, 4 * n + 2) - 1);
        puffs.push_back({{reach * std::cos(angle), height, reach * std::sin(angle)},
                         0.18 + 0.1 * uniform(seed, 4 * n + 3)});
    }
    return puffs;
}

/// max over puffs of 1 - |p - c| / r, with y stretched by 1.25 so the puffs are flattened.
double puffField(P3 p, const std::vector<Puff>& puffs) {
    double field = -1e300;
    for (const Puff& puff : puffs) {
        const double dx = p.x - puff.centre.x, dy = 1.25 * (p.y - puff.centre.y), dz = p.z - puff.centre.z;
        field = std::max(field, 1 - std::sqrt(dx * dx + dy * dy + dz * dz) / puff.radius);
    }
    return field;
}

/// 1 for |u| <= 0.85, 0 for |u| >= 1, smoothstep in between (u: the box coordinate in [-1, 1]).
double edgeFalloff(double u) {
    const double s = std::clamp((1 - std::abs(u)) / 0.15, 0.0, 1.0);
    return s * s * (3 - 2 * s);
}

float smokeDensity(const std::array<int, 3>& index, const std::vector<Puff>& puffs, std::uint64_t seed) {
    const P3 p = {kBoxLower[0] + kVoxelSize * index[0], kBoxLower[1] + kVoxelSize * index[1],
                  kBoxLower[2] + kVoxelSize * index[2]};
    double window = 1;
    for (int a = 0; a < 3; ++a) window *= edgeFalloff(2.0 * index[a] / (kDims[a] - 1) - 1);
    if (window == 0) return 0;
    const P3 q = 3.0 * p;
    const P3 warp = {fbm(q, seed + 100), fbm(q, seed + 200), fbm(q, seed + 300)};
    const double field = puffField(p + 0.15 * warp, puffs) + 0.8 * fbm(5.0 * p, seed + 400);
    return float(std::clamp(field, 0.0, 1.0) * window);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Writes the procedural smoke cloud of scenes/smoke/ as an OpenVDB float grid named 'density'."};
    std::string out;
    std::uint64_t seed = 1;
    app.add_option("out", out, "the .vdb file to write")->required();
    app.add_option("--seed", seed, "noise seed (default 1)");
    CLI11_PARSE(app, argc, argv);

    const std::vector<Puff> puffs = makePuffs(seed);
    std::vector<float> values(std::size_t(kDims[0]) * kDims[1] * kDims[2]);
    std::size_t n = 0, active = 0;
    float maxDensity = 0;
    for (int z = 0; z < kDims[2]; ++z)
        for (int y = 0; y < kDims[1]; ++y)
            for (int x = 0; x < kDims[0]; ++x, ++n) {
                values[n] = smokeDensity({x, y, z}, puffs, seed);
                active += values[n] > 0;
                maxDensity = std::max(maxDensity, values[n]);
            }
    try {
        spbpm::writeDensityGrid(out, "density", {0, 0, 0}, kDims, values, kVoxelSize,
                                spbpm::Vec3(float(kBoxLower[0]), float(kBoxLower[1]), float(kBoxLower[2])));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm-make-smoke: %s\n", e.what());
        return 1;
    }
    std::printf("%s: %zu of %d x %d x %d voxels active, largest density %.3f\n", out.c_str(), active, kDims[0],
                kDims[1], kDims[2], double(maxDensity));
    return 0;
}
