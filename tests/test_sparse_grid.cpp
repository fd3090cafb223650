// Tests of media/sparse_grid (bricks of 8^3 voxels with their apron, in nodes
// of 16^3 bricks) and of the majorant walk over it (media/majorant): lookups
// equal a brute-force trilinear interpolation of the voxels, memory follows the
// non-zero voxels and not their box, the stream between processes round-trips
// and refuses damage, and the walk's pieces bound the extinction, cover every
// non-zero stretch of a ray and skip what is empty.
#include <catch2/catch.hpp>

#include <climits>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/random.h"
#include "core/warp.h"
#include "media/majorant.h"
#include "media/sparse_grid.h"

using namespace spbpm;
using Catch::Matchers::Contains;

namespace {

/// Voxels given one by one; every other voxel is 0.
struct Voxels {
    std::map<IndexCoord, float> values;

    float at(IndexCoord v) const {
        auto it = values.find(v);
        return it == values.end() ? 0.0f : it->second;
    }
    /// Trilinear interpolation, voxel centres at integers (the reference).
    double interpolate(Vec3 p) const {
        const int i = int(std::floor(p.x)), j = int(std::floor(p.y)), k = int(std::floor(p.z));
        const double f[3] = {p.x - i, p.y - j, p.z - k};
        double sum = 0;
        for (int c = 0; c < 8; ++c) {
            const int dx = c & 1, dy = c >> 1 & 1, dz = c >> 2;
            sum += at({i + dx, j + dy, k + dz}) * (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]);
        }
        return sum;
    }
    /// One box per voxel, as the leaves' boxes are for an OpenVDB grid.
    SparseGrid build() const {
        std::vector<SparseGrid::ActiveBox> boxes;
        for (const auto& [v, value] : values) boxes.push_back({v, v});
        return SparseGrid::build(boxes, [&](IndexCoord lower, float* out) {
            for (int z = 0; z < 9; ++z)
                for (int y = 0; y < 9; ++y)
                    for (int x = 0; x < 9; ++x) *out++ = at({lower[0] + x, lower[1] + y, lower[2] + z});
        });
    }
};

/// Two blobs of random voxels, in nodes far apart, one across negative coordinates.
Voxels twoBlobs() {
    Voxels v;
    Rng rng(3);
    for (IndexCoord centre : {IndexCoord{-5, 3, -130}, IndexCoord{600, 200, 7}})
        for (int z = -6; z <= 6; ++z)
            for (int y = -6; y <= 6; ++y)
                for (int x = -6; x <= 6; ++x)
                    if (rng.uniform() < 0.7f) v.values[{centre[0] + x, centre[1] + y, centre[2] + z}] = 0.1f + rng.uniform();
    return v;
}

}  // namespace

TEST_CASE("sparse grid: lookups equal the trilinear interpolation of its voxels", "[sparse_grid]") {
    const Voxels voxels = twoBlobs();
    const SparseGrid grid = voxels.build();
    for (const auto& [v, value] : voxels.values) REQUIRE(grid.voxel(v) == value);
    Rng rng(4);
    for (int n = 0; n < 20000; ++n) {
        // Around either blob, and anywhere in the box between them (nearly all 0).
        const IndexCoord c = n % 3 == 0 ? IndexCoord{-5, 3, -130} : n % 3 == 1 ? IndexCoord{600, 200, 7} : IndexCoord{300, 100, -60};
        const float reach = n % 3 == 2 ? 400.0f : 9.0f;
        const Vec3 p(float(c[0]) + reach * (2 * rng.uniform() - 1), float(c[1]) + reach * (2 * rng.uniform() - 1),
                     float(c[2]) + reach * (2 * rng.uniform() - 1));
        INFO("at (" << p.x << ", " << p.y << ", " << p.z << ")");
        REQUIRE(grid.interpolate(p) == Approx(voxels.interpolate(p)).margin(1e-6));
    }
    CHECK(grid.interpolate(Vec3(NAN, 0, 0)) == 0);
    CHECK(grid.interpolate(Vec3(1e9f, 0, 0)) == 0);
}

TEST_CASE("sparse grid: memory follows the non-zero voxels, not their box", "[sparse_grid]") {
    const Voxels voxels = twoBlobs();
    const SparseGrid grid = voxels.build();
    // Each blob of 13^3 voxels touches at most 3^3 bricks (with the aprons) in at most 8 nodes.
    CHECK(grid.brickCount() <= 2 * 27);
    CHECK(grid.nodeCount() <= 2 * 8);
    // The box spans some 606 x 198 x 150 voxels (72 MB of floats, dense); the grid holds
    // its bricks, its nodes' slot tables and the index of 5 x 3 x 3 nodes.
    CHECK(grid.bytes() < 2 * 27 * 729 * 4 + 16 * 4096 * 4 + 64 * 4 + 1024);

    // A constant box: the bricks whose 9^3 voxels it fills share one copy, and
    // bricks of zeros are left out.
    std::vector<SparseGrid::ActiveBox> boxes = {{{0, 0, 0}, {63, 63, 63}, true, 0.25f}, {{200, 0, 0}, {207, 7, 7}, true, 0.0f}};
    int filled = 0;
    const SparseGrid constant = SparseGrid::build(boxes, [&](IndexCoord lower, float* out) {
        ++filled;
        for (int z = 0; z < 9; ++z)
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 9; ++x) {
                    const IndexCoord v{lower[0] + x, lower[1] + y, lower[2] + z};
                    const bool inside = v[0] >= 0 && v[1] >= 0 && v[2] >= 0 && v[0] <= 63 && v[1] <= 63 && v[2] <= 63;
                    *out++ = inside ? 0.25f : 0.0f;
                }
    });
    // The 64^3 box touches bricks -1..7 on each axis: 7^3 of them inside (0..6), the rest
    // filled one by one; the box of zeros touches 2^3 bricks, all filled, none kept.
    CHECK(filled == 9 * 9 * 9 - 7 * 7 * 7 + 8);
    CHECK(constant.brickCount() == 9 * 9 * 9 - 7 * 7 * 7 + 1);
    CHECK(constant.interpolate(Vec3(30.2f, 17.5f, 44.9f)) == 0.25f);
    CHECK(constant.interpolate(Vec3(63.5f, 10, 10)) == Approx(0.125f));
    CHECK(constant.interpolate(Vec3(203, 3, 3)) == 0);
}

TEST_CASE("sparse grid: boxes it cannot index are refused, saying why", "[sparse_grid]") {
    auto zero = [](IndexCoord, float* out) { std::memset(out, 0, SparseGrid::kBrickValues * sizeof(float)); };
    const std::vector<SparseGrid::ActiveBox> apart = {{{0, 0, 0}, {0, 0, 0}}, {{70000, 5, 5}, {70000, 5, 5}}};
    CHECK_THROWS_WITH(SparseGrid::build(apart, zero), Contains("span 70001 x 6 x 6 voxels: more than 65536 on a side, the most spbpm holds"));
    // Bricks that many boxes touch count once: 2.2e6 one-voxel boxes at one voxel
    // touch the same 8 bricks (17.6e6 times, more than 2^24).
    const std::vector<SparseGrid::ActiveBox> same(2200000, SparseGrid::ActiveBox{{8, 8, 8}, {8, 8, 8}, true, 1.0f});
    const SparseGrid one = SparseGrid::build(same, [](IndexCoord lower, float* out) {
        for (int z = 0; z < 9; ++z)
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 9; ++x) *out++ = lower[0] + x == 8 && lower[1] + y == 8 && lower[2] + z == 8 ? 1.0f : 0.0f;
    });
    CHECK(one.brickCount() == 8);
    CHECK(one.voxel({8, 8, 8}) == 1.0f);
    // A tile of 4096^3 voxels (an OpenVDB root tile) touches 513^3 bricks.
    const std::vector<SparseGrid::ActiveBox> huge = {{{0, 0, 0}, {4095, 4095, 4095}, true, 1.0f}};
    CHECK_THROWS_WITH(SparseGrid::build(huge, zero), Contains("touch more than 2^24 bricks of 8^3 voxels, the most spbpm holds"));
    // Voxels at the ends of OpenVDB's coordinates: the index's box would leave int.
    const std::vector<SparseGrid::ActiveBox> far = {{{INT_MIN, 0, 0}, {INT_MIN, 0, 0}}}, farUp = {{{0, INT_MAX, 0}, {0, INT_MAX, 0}}};
    CHECK_THROWS_WITH(SparseGrid::build(far, zero), Contains("voxels from index (0, 0, 0), the most spbpm holds"));
    CHECK_THROWS_WITH(SparseGrid::build(farUp, zero), Contains("voxels from index (0, 0, 0), the most spbpm holds"));
}

TEST_CASE("sparse grid: the stream between processes round-trips and refuses damage", "[sparse_grid]") {
    const SparseGrid grid = twoBlobs().build();
    std::string bytes;
    grid.write([&](const void* data, std::size_t size) { bytes.append(static_cast<const char*>(data), size); });
    auto readFrom = [](const std::string& b) {
        std::size_t at = 0;
        return SparseGrid::read([&](void* data, std::size_t size) {
            const std::size_t n = std::min(size, b.size() - at);
            std::memcpy(data, b.data() + at, n);
            at += n;
            return n;
        });
    };
    const SparseGrid back = readFrom(bytes);
    CHECK(back.bytes() == grid.bytes());
    Rng rng(6);
    for (int n = 0; n < 2000; ++n) {
        const Vec3 p(-12 + 20 * rng.uniform(), -4 + 14 * rng.uniform(), -137 + 14 * rng.uniform());
        REQUIRE(back.interpolate(p) == grid.interpolate(p));
    }
    CHECK_THROWS_WITH(readFrom(bytes.substr(0, bytes.size() - 5)), Contains("ends too soon"));
    // The first node's first slot points past the bricks.
    std::string damaged = bytes;
    const std::size_t nodeIndex = 2 * sizeof(IndexCoord) + sizeof(std::uint64_t);
    const std::size_t nodes = std::size_t(grid.nodeCounts()[0]) * grid.nodeCounts()[1] * grid.nodeCounts()[2];
    const std::size_t slots = nodeIndex + nodes * 4 + sizeof(std::uint64_t);
    const std::int32_t past = std::int32_t(grid.brickCount());
    std::memcpy(&damaged[slots], &past, sizeof past);
    CHECK_THROWS_WITH(readFrom(damaged), Contains("damaged"));
}

namespace {

/// sigma_t of a medium of the grid: sigma * density at a world point (index = world here).
struct GridExtinction {
    const SparseGrid& grid;
    float sigma;
    float at(Vec3 p) const { return sigma * grid.interpolate(p); }
};

}  // namespace

TEST_CASE("majorants: the walk bounds the extinction, covers it, and skips empty nodes and bricks", "[sparse_grid][tracking]") {
    const Voxels voxels = twoBlobs();
    const SparseGrid grid = voxels.build();
    const float sigma = 3;
    const GridExtinction extinction{grid, sigma};
    const Vec3 infinite(INFINITY, INFINITY, INFINITY);
    // voxelLength 1 refines some bricks (random voxels), 1e-3 none: both walks must hold.
    for (float voxelLength : {1.0f, 1e-3f}) {
        const MajorantTree tree(grid, Transform(), -infinite, infinite, sigma, voxelLength);
        INFO("voxel length " << voxelLength << ", refined bricks " << tree.refinedBricks());
        CHECK((tree.refinedBricks() > 0) == (voxelLength == 1.0f));
        Rng rng(7);
        for (int ray = 0; ray < 3000; ++ray) {
            // From near one blob to near the other, or through one.
            const Vec3 a(-5 + 12 * (2 * rng.uniform() - 1), 3 + 12 * (2 * rng.uniform() - 1), -130 + 12 * (2 * rng.uniform() - 1));
            const Vec3 b = ray % 2 ? Vec3(600 + 12 * (2 * rng.uniform() - 1), 200 + 12 * (2 * rng.uniform() - 1), 7 + 12 * (2 * rng.uniform() - 1))
                                   : a + sampleUniformSphere({rng.uniform(), rng.uniform()}) * 30;
            const float tMax = length(b - a);
            const Vec3 d = (b - a) / tMax;
            MajorantIterator it(tree, a, d, tMax);
            MajorantPiece piece;
            float last = 0, covered = 0;
            while (it.next(piece)) {
                REQUIRE(piece.t0 >= last - 1e-3f);
                REQUIRE(piece.t1 > piece.t0);
                REQUIRE(piece.t1 <= tMax * (1 + 1e-6f));
                REQUIRE(piece.mu > 0);
                last = piece.t1;
                covered += piece.t1 - piece.t0;
                for (int k = 0; k < 4; ++k) {
                    const float t = piece.t0 + (piece.t1 - piece.t0) * rng.uniform();
                    REQUIRE(extinction.at(a + d * t) <= piece.mu * (1 + 1e-5f));
                }
            }
            // The pieces lie within the blobs' bricks: between the blobs they skip
            // some 600 voxels of empty nodes.
            if (ray % 2) REQUIRE(covered < 0.2f * tMax);
            for (int k = 0; k < 32; ++k) {
                const float t = tMax * rng.uniform();
                bool inPiece = false;
                MajorantIterator again(tree, a, d, tMax);
                while (again.next(piece)) inPiece |= t >= piece.t0 && t <= piece.t1;
                if (!inPiece) REQUIRE(extinction.at(a + d * t) == 0);
            }
        }
    }
}

TEST_CASE("majorants: a thin dense sheet refines its bricks, a constant block does not", "[sparse_grid][tracking]") {
    // A sheet one voxel thick at x = 20 of density 1, and a 32^3 block of 0.5.
    std::vector<SparseGrid::ActiveBox> boxes = {{{20, 0, 0}, {20, 31, 31}}, {{64, 0, 0}, {95, 31, 31}, true, 0.5f}};
    const SparseGrid grid = SparseGrid::build(boxes, [](IndexCoord lower, float* out) {
        for (int z = 0; z < 9; ++z)
            for (int y = 0; y < 9; ++y)
                for (int x = 0; x < 9; ++x) {
                    const int i = lower[0] + x, j = lower[1] + y, k = lower[2] + z;
                    const bool yz = j >= 0 && j <= 31 && k >= 0 && k <= 31;
                    *out++ = yz && i == 20 ? 1.0f : yz && i >= 64 && i <= 95 ? 0.5f : 0.0f;
                }
    });
    // At 1e4 per unit of density, a brick that the sheet crosses costs 8e4 x 7/8 null
    // collisions a crossing unrefined; the block's bricks inside are constant.
    const Vec3 infinite(INFINITY, INFINITY, INFINITY);
    const MajorantTree tree(grid, Transform(), -infinite, infinite, 1e4f, 1.0f);
    // The sheet's 4 x 4 bricks (x in 16 .. 24), and the apron bricks on the block's low faces.
    CHECK(tree.refinedBricks() >= 4 * 4);
    // A ray along x through y = z = 10.5 sees the sheet as a piece about 2 voxels
    // long (the cells 19..21 that read x = 20), and the block as 8-voxel bricks.
    MajorantIterator it(tree, Vec3(0, 10.5f, 10.5f), Vec3(1, 0, 0), 100);
    MajorantPiece piece;
    float sheet = 0, block = 0;
    while (it.next(piece)) {
        if (piece.t1 <= 40) sheet += piece.t1 - piece.t0;
        else block += piece.t1 - piece.t0;
        if (piece.t0 >= 64 && piece.t1 <= 95) CHECK(piece.mu == 0.5e4f);
    }
    CHECK(sheet == Approx(2).margin(1e-4));
    CHECK(block == Approx(33).margin(1e-4));  // 63 .. 96, where the trilinear density is not 0
}
