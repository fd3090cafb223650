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

namespace {

constexpr double kVoxelSize = 0.02;
constexpr spbpm::IndexCoord kDims = {71, 41, 71};
constexpr std::array<double, 3> kBoxLower = {-0.7, -0.15, -0.7};

struct P3 {
    double x, y, z;
};
P3 operator+(P3 a, P3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
P3 operator*(double s, P3 a) { return {s * a.x, s * a.y, s * a.z}; }

/// A 64-bit finaliser (splitmix64): every input bit affects every output bit.
std::uint64_t mix(std::uint64_t h) {
    h += 0x9e3779b97f4a7c15ull;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return h ^ (h >> 31);
}

std::uint64_t hashLattice(std::int64_t i, std::int64_t j, std::int64_t k, std::uint64_t seed) {
    return mix(mix(mix(mix(seed) ^ std::uint64_t(i)) ^ std::uint64_t(j)) ^ std::uint64_t(k));
}

/// Perlin's gradient noise: at each lattice point one of the 12 cube-edge gradients,
/// blended with the quintic fade 6t^5 - 15t^4 + 10t^3. Zero at lattice points, in about [-1, 1].
double gradientNoise(P3 p, std::uint64_t seed) {
    static constexpr int kGradients[12][3] = {{1, 1, 0}, {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1}, {-1, 0, 1},
                                              {1, 0, -1}, {-1, 0, -1}, {0, 1, 1}, {0, -1, 1}, {0, 1, -1}, {0, -1, -1}};
    const double fi = std::floor(p.x), fj = std::floor(p.y), fk = std::floor(p.z);
    const double f[3] = {p.x - fi, p.y - fj, p.z - fk};
    auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
    double result = 0;
    for (int c = 0; c < 8; ++c) {
        const int corner[3] = {c & 1, (c >> 1) & 1, (c >> 2) & 1};
        const int* g = kGradients[hashLattice(std::int64_t(fi) + corner[0], std::int64_t(fj) + corner[1],
                                              std::int64_t(fk) + corner[2], seed) % 12];
        double weight = 1, dotGrad = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = f[a] - corner[a];
            dotGrad += g[a] * d;
            weight *= corner[a] ? fade(f[a]) : 1 - fade(f[a]);
        }
        result += weight * dotGrad;
    }
    return result;
}

/// Fractal Brownian motion: sum over octaves o of 2^-o noise(2^o p), divided by the
/// sum of the weights.
double fbm(P3 p, std::uint64_t seed, int octaves = 5) {
    double sum = 0, weight = 1, weights = 0;
    for (int o = 0; o < octaves; ++o, weight *= 0.5, p = 2.0 * p) {
        sum += weight * gradientNoise(p, seed + std::uint64_t(o));
        weights += weight;
    }
    return sum / weights;
}

struct Puff {
    P3 centre;
    double radius;
};

/// A uniform double in [0, 1) from a counter.
double uniform(std::uint64_t seed, std::uint64_t n) { return double(mix(seed ^ mix(n)) >> 11) * 0x1.0p-53; }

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
