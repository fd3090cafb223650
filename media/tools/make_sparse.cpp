// spbpm-make-sparse OUT.vdb --kind blobs|deck|fireball [--seed N]: writes a sparse
// OpenVDB float grid named `density`, the volumes that production files are:
// a few active voxels in a large box (and for the fireball, a temperature grid).
//
//   blobs: two 32^3 cubes of density 1, 1002 voxels apart corner to corner
//          (65,536 active voxels, all tiles, in a box of 1002^3), voxel size
//          0.002, centred on the origin: the voxel centres span [-1.001, 1.001]^3.
//   deck:  a deck of cloud 2048 x 256 x 1024 voxels (voxel size 1/512: the box
//          is 4 x 0.5 x 2, centred on the origin), its thickness over each
//          column fractal noise, its density highest mid-layer: about 1.1e8
//          active voxels where the box holds 5.4e8.
//   fireball: an explosion-like ball of soot, 64^3 voxels of size 1/64 centred
//          on the origin (radius about 0.42), its density
//          2 clamp(1 - r / R(x), 0, 1)^0.5, R = 0.42 (1 + 0.3 fbm), and a grid
//          `temperature` in kelvin, 2400 clamp(1 - r / (0.85 R), 0, 1)^0.3 (1 + 0.15 fbm'):
//          a glowing core inside a darker shell.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "media/density_grid.h"
#include "media/tools/noise.h"

using namespace spbpm;
using namespace spbpm::noise;

namespace {

void twoBlobs(const VoxelSetter& set) {
    for (int corner : {0, 970})
        for (int z = 0; z < 32; ++z)
            for (int y = 0; y < 32; ++y)
                for (int x = 0; x < 32; ++x) set({corner + x, corner + y, corner + z}, 1.0f);
}

constexpr int kDeck[3] = {2048, 256, 1024};

/// Over each column, a layer centred at y = 128 + 40 n1, n1 a slow noise, of
/// thickness 144 clamp(2.2 n2 + 0.35, 0, 1) voxels (n2 a faster one), the density
/// 0.8 (1 - u^2) at u = (y - centre) / half-thickness.
void cloudDeck(const VoxelSetter& set, std::uint64_t seed) {
    for (int z = 0; z < kDeck[2]; ++z)
        for (int x = 0; x < kDeck[0]; ++x) {
            const P3 p = {x / 400.0, 0.5, z / 400.0};
            const double centre = 128 + 40 * fbm(0.5 * p, seed, 3);
            const double half = 72 * std::clamp(2.2 * fbm(p, seed + 10) + 0.35, 0.0, 1.0);
            if (half < 1) continue;
            const int y0 = std::max(0, int(std::ceil(centre - half))), y1 = std::min(kDeck[1] - 1, int(std::floor(centre + half)));
            for (int y = y0; y <= y1; ++y) {
                const double u = (y - centre) / half;
                set({x, y, z}, float(0.8 * (1 - u * u)));
            }
        }
}

constexpr int kFireballSide = 64;

/// The fireball's radius at voxel v, its radial distance r, and a noise that breaks up its core.
struct FireballPoint {
    double r, radius, core;
};

FireballPoint fireballPoint(IndexCoord v, std::uint64_t seed) {
    const double h = (kFireballSide - 1) / 2.0;
    const P3 p = {(v[0] - h) / kFireballSide, (v[1] - h) / kFireballSide, (v[2] - h) / kFireballSide};
    const double r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    return {r, 0.42 * (1 + 0.3 * fbm(4.0 * p, seed, 4)), fbm(7.0 * p, seed + 20, 3)};
}

/// Sets the density (temperature: false) or the temperature of the fireball's voxels.
void fireball(const VoxelSetter& set, std::uint64_t seed, bool temperature) {
    for (int z = 0; z < kFireballSide; ++z)
        for (int y = 0; y < kFireballSide; ++y)
            for (int x = 0; x < kFireballSide; ++x) {
                const FireballPoint f = fireballPoint({x, y, z}, seed);
                const double shell = std::clamp(1 - f.r / f.radius, 0.0, 1.0);
                const double core = std::clamp(1 - f.r / (0.85 * f.radius), 0.0, 1.0);
                const double value = temperature ? 2400 * std::pow(core, 0.3) * (1 + 0.15 * f.core) : 2 * std::sqrt(shell);
                if (value > 0) set({x, y, z}, float(value));
            }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Writes a sparse OpenVDB float grid named 'density': two distant blobs, a deck of cloud, or a fireball (with 'temperature')."};
    std::string out, kind;
    std::uint64_t seed = 1;
    app.add_option("out", out, "the .vdb file to write")->required();
    app.add_option("--kind", kind, "blobs | deck | fireball")->required()->check(CLI::IsMember({"blobs", "deck", "fireball"}));
    app.add_option("--seed", seed, "the deck's or fireball's noise seed (default 1)");
    CLI11_PARSE(app, argc, argv);
    try {
        if (kind == "fireball") {
            const double voxel = 1.0 / kFireballSide;
            const Vec3 lower(float(-0.5 + 0.5 * voxel));
            const auto active = writeSparseDensityGrids(out, {{"density", [&](const VoxelSetter& set) { fireball(set, seed, false); }, voxel, lower},
                                                              {"temperature", [&](const VoxelSetter& set) { fireball(set, seed, true); }, voxel, lower}});
            std::printf("%s: %llu active density voxels, %llu temperature voxels\n", out.c_str(),
                        static_cast<unsigned long long>(active[0]), static_cast<unsigned long long>(active[1]));
            return 0;
        }
        const bool blobs = kind == "blobs";
        const double voxel = blobs ? 0.002 : 1.0 / 512;
        const Vec3 lower = blobs ? Vec3(-1.001f) : Vec3(-2 + 0.5f / 512, -0.25f + 0.5f / 512, -1 + 0.5f / 512);
        const std::uint64_t active = writeSparseDensityGrids(out, {{"density", [&](const VoxelSetter& set) {
            if (blobs) twoBlobs(set);
            else cloudDeck(set, seed);
        }, voxel, lower}}).front();
        std::printf("%s: %llu active voxels\n", out.c_str(), static_cast<unsigned long long>(active));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm-make-sparse: %s\n", e.what());
        return 1;
    }
    return 0;
}
