// Tests of media/density_grid (the vdb medium's density of docs/scene-format.md):
// trilinear interpolation in index space with voxel centres at integer index
// coordinates, zero outside the active voxels, the grid's index-to-world transform,
// maxima over index boxes, and refusal of bad voxels and bad files. The grids are
// written with writeDensityGrid; OpenVDB itself stays out of the tests.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/transform.h"
#include "media/density_grid.h"


// ASan's operator new aborts on an impossible size where a normal build throws.
#if defined(__SANITIZE_ADDRESS__)  // gcc
#define SPBPM_UNDER_ASAN 1
#elif defined(__has_feature)        // clang
#if __has_feature(address_sanitizer)
#define SPBPM_UNDER_ASAN 1
#endif
#endif
#ifndef SPBPM_UNDER_ASAN
#define SPBPM_UNDER_ASAN 0
#endif
using namespace spbpm;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// A fresh empty folder, removed with everything in it at scope exit.
struct TempDir {
    fs::path path;
    TempDir() {
        static int counter = 0;
        path = fs::temp_directory_path() /
               ("spbpm-test-density-grid-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
};

// The values of a dims[0] x dims[1] x dims[2] block, f(x, y, z) at local voxel (x, y, z).
template <typename F>
std::vector<float> block(IndexCoord dims, F f) {
    std::vector<float> values;
    for (int z = 0; z < dims[2]; ++z)
        for (int y = 0; y < dims[1]; ++y)
            for (int x = 0; x < dims[0]; ++x) values.push_back(float(f(x, y, z)));
    return values;
}

// The message of the std::runtime_error that loading grid `name` of `path` throws.
std::string loadErrorOf(const std::string& path, const std::string& name = "density") {
    try {
        DensityGrid::load(path, name);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    FAIL("no error loading " << path);
    return {};
}

std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

// A 4^3 linear ramp 1 + x + 2y + 3z (x, y, z: index coordinates) at index origin (2, -3, 5).
constexpr IndexCoord kRampOrigin = {2, -3, 5};
double ramp(double x, double y, double z) { return 1 + x + 2 * y + 3 * z; }

std::unique_ptr<DensityGrid> writeAndLoadRamp(const TempDir& dir) {
    const std::string path = dir.file("ramp.vdb");
    writeDensityGrid(path, "density", kRampOrigin, {4, 4, 4}, block({4, 4, 4}, [](int x, int y, int z) {
                         return ramp(x + kRampOrigin[0], y + kRampOrigin[1], z + kRampOrigin[2]);
                     }),
                     0.1, Vec3(0, 0, 0));
    return DensityGrid::load(path, "density");
}

}  // namespace

TEST_CASE("density grid: voxel values at integer index coordinates, trilinear in between", "[density_grid]") {
    TempDir dir;
    auto grid = writeAndLoadRamp(dir);
    for (int z = 5; z < 9; ++z)
        for (int y = -3; y < 1; ++y)
            for (int x = 2; x < 6; ++x) CHECK(grid->density(Vec3(x, y, z)) == Approx(ramp(x, y, z)));
    // Trilinear interpolation reproduces a linear function exactly between the voxels.
    for (Vec3 p : {Vec3(2.5f, -2.25f, 6.75f), Vec3(4.9f, -0.1f, 5.01f), Vec3(3.3f, -1.7f, 7.6f)})
        CHECK(grid->density(p) == Approx(ramp(p.x, p.y, p.z)).epsilon(1e-5));
    CHECK(grid->activeLower() == IndexCoord{2, -3, 5});
    CHECK(grid->activeUpper() == IndexCoord{5, 0, 8});
}

TEST_CASE("density grid: zero outside the active voxels", "[density_grid]") {
    TempDir dir;
    const std::string path = dir.file("voxel.vdb");
    // One active voxel of 0.8 at index (0, 0, 0), between two zeros (left inactive).
    writeDensityGrid(path, "density", {-1, 0, 0}, {3, 1, 1}, {0.0f, 0.8f, 0.0f}, 0.1, Vec3(0, 0, 0));
    auto grid = DensityGrid::load(path, "density");
    CHECK(grid->activeLower() == IndexCoord{0, 0, 0});
    CHECK(grid->activeUpper() == IndexCoord{0, 0, 0});
    CHECK(grid->density(Vec3(0, 0, 0)) == Approx(0.8));
    // Halfway to an inactive neighbour, on any side, is half the voxel's value.
    for (Vec3 p : {Vec3(0.5f, 0, 0), Vec3(-0.5f, 0, 0), Vec3(0, 0.5f, 0), Vec3(0, 0, -0.5f)})
        CHECK(grid->density(p) == Approx(0.4));
    CHECK(grid->density(Vec3(0.5f, 0.5f, 0.5f)) == Approx(0.1));
    for (Vec3 p : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, -1), Vec3(1.5f, 0, 0), Vec3(40, -3, 7),
                   Vec3(std::numeric_limits<float>::quiet_NaN(), 0, 0)})
        CHECK(grid->density(p) == 0);
}

TEST_CASE("density grid: zeros kept active still read 0, and widen the active box", "[density_grid]") {
    TempDir dir;
    const std::string path = dir.file("zeros.vdb");
    writeDensityGrid(path, "density", {0, 0, 0}, {3, 1, 1}, {0.0f, 0.8f, 0.0f}, 0.1, Vec3(0, 0, 0), true);
    auto grid = DensityGrid::load(path, "density");
    CHECK(grid->activeLower() == IndexCoord{0, 0, 0});
    CHECK(grid->activeUpper() == IndexCoord{2, 0, 0});
    CHECK(grid->density(Vec3(1.5f, 0, 0)) == Approx(0.4));
    CHECK(grid->density(Vec3(2, 0, 0)) == 0);
}

TEST_CASE("density grid: constant blocks (stored as active tiles) are active", "[density_grid]") {
    TempDir dir;
    const std::string path = dir.file("tiles.vdb");
    // 16^3 voxels of 0.5 aligned to OpenVDB's 8^3 leaves: written as tiles.
    writeDensityGrid(path, "density", {8, 0, -16}, {16, 16, 16}, block({16, 16, 16}, [](int, int, int) { return 0.5; }),
                     0.1, Vec3(0, 0, 0));
    auto grid = DensityGrid::load(path, "density");
    CHECK(grid->activeLower() == IndexCoord{8, 0, -16});
    CHECK(grid->activeUpper() == IndexCoord{23, 15, -1});
    CHECK(grid->density(Vec3(15.5f, 7.5f, -8.5f)) == Approx(0.5));
    CHECK(grid->density(Vec3(23.5f, 7, -8)) == Approx(0.25));
    CHECK(grid->activeVoxels() == 16 * 16 * 16);
    CHECK(grid->voxels().voxel({8, 0, -16}) == 0.5f);
    CHECK(grid->voxels().voxel({7, 0, -16}) == 0);
    // 32^3 of them touch 5^3 bricks (with their aprons): the 3^3 inside
    // hold 0.5 only and share one copy.
    const std::string larger = dir.file("larger.vdb");
    writeDensityGrid(larger, "density", {8, 0, -16}, {32, 32, 32}, block({32, 32, 32}, [](int, int, int) { return 0.5; }),
                     0.1, Vec3(0, 0, 0));
    auto shared = DensityGrid::load(larger, "density");
    CHECK(shared->activeVoxels() == 32 * 32 * 32);
    CHECK(shared->voxels().brickCount() == 125 - 27 + 1);
    CHECK(shared->density(Vec3(20.3f, 11.1f, -2.7f)) == Approx(0.5));
}

TEST_CASE("density grid: two blobs 1002 voxels apart are held in the memory of their voxels", "[density_grid]") {
    // A dense copy of their box would be 1002^3 floats (4 GB).
    TempDir dir;
    const std::string path = dir.file("blobs.vdb");
    auto ball = [](IndexCoord v, int corner) {
        double r2 = 0;
        for (int a = 0; a < 3; ++a) r2 += (v[a] - corner - 15.5) * (v[a] - corner - 15.5);
        return float(std::max(0.0, 1 - r2 / (16.0 * 16.0)));
    };
    const std::uint64_t written = writeSparseDensityGrids(path, {{"density", [&](const VoxelSetter& set) {
        for (int corner : {0, 970})
            for (int z = corner; z < corner + 32; ++z)
                for (int y = corner; y < corner + 32; ++y)
                    for (int x = corner; x < corner + 32; ++x) set({x, y, z}, ball({x, y, z}, corner));
    }, 0.002, Vec3(0, 0, 0)}}).front();
    CHECK(written == 2 * 32 * 32 * 32);
    auto grid = DensityGrid::load(path, "density");
    CHECK(grid->activeVoxels() == written);
    CHECK(grid->activeUpper() == IndexCoord{1001, 1001, 1001});
    // Each blob touches 5^3 bricks in at most 8 nodes of 4096 slots.
    CHECK(grid->voxels().bytes() < 2 * (125 * 729 + 8 * 4096) * 4 + 1000 * 4 + 1024);
    for (int corner : {0, 970})
        for (Vec3 p : {Vec3(15.5f, 15.5f, 15.5f), Vec3(3.25f, 20.5f, 9.75f)}) {
            const Vec3 q = p + Vec3(float(corner));
            const int i = int(q.x), j = int(q.y), k = int(q.z);
            const float fx = q.x - float(i), fy = q.y - float(j), fz = q.z - float(k);
            double expected = 0;
            for (int c = 0; c < 8; ++c) {
                const int dx = c & 1, dy = c >> 1 & 1, dz = c >> 2;
                expected += ball({i + dx, j + dy, k + dz}, corner) * (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz);
            }
            CHECK(grid->density(q) == Approx(expected).margin(1e-6));
        }
    CHECK(grid->density(Vec3(500, 500, 500)) == 0);
}

TEST_CASE("density grid: several grids of one file, read in one pass, each checked against its range", "[density_grid]") {
    TempDir dir;
    const std::string path = dir.file("two.vdb");
    auto ramp4 = [](double scale) {
        return [scale](const VoxelSetter& set) {
            for (int z = 0; z < 4; ++z)
                for (int y = 0; y < 4; ++y)
                    for (int x = 0; x < 4; ++x) set({x, y, z}, float(scale * (1 + x + 2 * y + 3 * z)));
        };
    };
    const auto counts = writeSparseDensityGrids(path, {{"density", ramp4(1), 0.1, Vec3(0)}, {"albedo", ramp4(1.0 / 19), 0.1, Vec3(0)}});
    CHECK(counts == std::vector<std::uint64_t>{64, 64});
    auto grids = DensityGrid::loadAll(path, {{"density"}, {"albedo", 1, "albedos"}});
    REQUIRE(grids.size() == 2);
    CHECK(grids[0]->density(Vec3(1.5f, 2, 0.25f)) == Approx(1 + 1.5 + 4 + 0.75));
    CHECK(grids[1]->density(Vec3(3, 3, 3)) == Approx(1));
    CHECK(grids[1]->density(Vec3(1.5f, 2, 0.25f)) == Approx((1 + 1.5 + 4 + 0.75) / 19));
    // The density as an albedo holds 19 at its upper corner: refused, naming the grid and voxel.
    try {
        DensityGrid::loadAll(path, {{"albedo", 1, "albedos"}, {"density", 1, "albedos"}});
        FAIL("no error");
    } catch (const std::runtime_error& e) {
        CHECK_THAT(e.what(), Contains(path + ": grid 'density': voxel (") && Contains("albedos must lie in [0, 1]"));
    }
    CHECK_THROWS_WITH(DensityGrid::loadAll(path, {{"density"}, {"temperature"}}),
                      Contains(path + ": grid 'temperature': the file holds no grid of that name (its grids: 'density', 'albedo')"));
}

TEST_CASE("density grid: index-to-world is the voxel size and translation", "[density_grid]") {
    TempDir dir;
    const std::string path = dir.file("placed.vdb");
    writeDensityGrid(path, "smoke", {0, 0, 0}, {2, 2, 2}, std::vector<float>(8, 1.0f), 0.25, Vec3(1, -2, 3));
    auto grid = DensityGrid::load(path, "smoke");
    const Transform& m = grid->indexToWorld();
    for (Vec3 index : {Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(-4, 0.5f, 7)}) {
        Vec3 world = m.point(index);
        CHECK(world.x == Approx(1 + 0.25 * index.x));
        CHECK(world.y == Approx(-2 + 0.25 * index.y));
        CHECK(world.z == Approx(3 + 0.25 * index.z));
    }
    CHECK(m.determinant3() == Approx(0.25 * 0.25 * 0.25));
    Vec3 back = m.inverse().point(Vec3(1.5f, -1.5f, 3.5f));
    CHECK(back.x == Approx(2));
    CHECK(back.y == Approx(2));
    CHECK(back.z == Approx(2));
}

TEST_CASE("density grid: the voxels' values, and their count", "[density_grid]") {
    TempDir dir;
    auto grid = writeAndLoadRamp(dir);
    CHECK(grid->activeVoxels() == 64);
    for (int z = 4; z < 10; ++z)
        for (int y = -4; y < 2; ++y)
            for (int x = 1; x < 7; ++x) {
                const bool active = x >= 2 && x <= 5 && y >= -3 && y <= 0 && z >= 5 && z <= 8;
                CHECK(grid->voxels().voxel({x, y, z}) == Approx(active ? ramp(x, y, z) : 0));
            }
}

TEST_CASE("density grid: NaN, infinite and negative voxels are refused, naming the voxel", "[density_grid]") {
    TempDir dir;
    struct Case {
        float value;
        const char* shown;
    };
    for (Case c : {Case{std::numeric_limits<float>::quiet_NaN(), "nan"}, Case{INFINITY, "inf"}, Case{-0.5f, "-0.5"}}) {
        const std::string path = dir.file(std::string("bad-") + c.shown + ".vdb");
        std::vector<float> values(8, 0.25f);
        values[1 + 2 * (1 + 2 * 0)] = c.value;  // local (1, 1, 0): index (11, -4, 3)
        writeDensityGrid(path, "density", {10, -5, 3}, {2, 2, 2}, values, 0.1, Vec3(0, 0, 0));
        std::string message = loadErrorOf(path);
        INFO(message);
        CHECK_THAT(message, Contains(path + ": grid 'density': voxel (11, -4, 3) holds"));
        CHECK_THAT(message, Contains(c.shown, Catch::CaseSensitive::No));
        CHECK_THAT(message, Contains("densities must be finite and non-negative"));
    }
}

TEST_CASE("density grid: unreadable files and missing grids are refused with clear messages", "[density_grid]") {
    TempDir dir;
    const std::string missing = dir.file("missing.vdb");
    CHECK_THAT(loadErrorOf(missing), Contains(missing + ": grid 'density': no such file"));

    const std::string garbage = dir.file("garbage.vdb");
    writeBytes(garbage, std::string(4096, '\x5a') + "not a VDB file at all");
    CHECK_THAT(loadErrorOf(garbage), Contains(garbage + ": grid 'density': cannot read the file"));

    const std::string valid = dir.file("valid.vdb");
    writeDensityGrid(valid, "density", {0, 0, 0}, {16, 16, 16},
                     block({16, 16, 16}, [](int x, int y, int z) { return 0.01 * (x + y + z + 1); }), 0.1, Vec3(0, 0, 0));
    const std::string bytes = readBytes(valid);
    const std::string truncated = dir.file("truncated.vdb");
    // Cut within the voxel values: a cut within the tree's topology makes OpenVDB 10
    // leak a node when it throws (RootNode::readTopology), which LeakSanitizer reports.
    REQUIRE(bytes.size() > 4096);
    writeBytes(truncated, bytes.substr(0, bytes.size() - 256));
    CHECK_THAT(loadErrorOf(truncated), Contains(truncated + ": grid 'density': cannot read the file"));

    // Found by the fuzzer (scripts/fuzz.sh): a flipped bit in a compressed
    // block's size makes OpenVDB ask for 2^54 bytes.
    // (Not under ASan, whose operator new aborts on such a size instead of throwing.)
#if !SPBPM_UNDER_ASAN
    const std::string huge = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/corrupt-huge-size.vdb";
    CHECK_THAT(loadErrorOf(huge), Contains("it asks for more memory than there is (corrupt?)"));
#endif

    // Found by flipping bits of smoke.vdb: OpenVDB 10's own reader aborts on a
    // corrupted heap (readCompressedValues) or segfaults. It reads in a child
    // process, so either is an error naming the file, and the test goes on.
    const std::string corruptHeap = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/corrupt-heap.vdb";
    const std::string heapError = loadErrorOf(corruptHeap);
    CHECK_THAT(heapError, Contains(corruptHeap + ": grid 'density': cannot read the file: OpenVDB's reader"));
    CHECK_THAT(heapError, Contains("on it (corrupt?)"));
    // The segfault is OpenVDB reading past what it allocated: whether it faults
    // or first meets the end of the data depends on the heap the reading
    // process was forked with (a test case more in this binary moved it), so
    // the error is either, and names the file.
    const std::string corruptRead = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/corrupt-segfault.vdb";
    const std::string readError = loadErrorOf(corruptRead);
    INFO(readError);
    CHECK_THAT(readError, Contains(corruptRead + ": grid 'density': cannot read the file: "));
    const bool readerDied = readError.find("OpenVDB's reader") != std::string::npos &&  // crashed, or (ASan) failed
                            readError.find("on it (corrupt?)") != std::string::npos;
    CHECK((readerDied || readError.find("it ends too soon (truncated?)") != std::string::npos));

    // Found by the fuzzer: a corrupt tile whose box spans 4e9 voxels a side,
    // whose voxel count overflowed 64 bits and was refused with no file named.
    // (Its value is negative: that refuses it now, naming the file. Under the
    // sanitizers, UBSan stops OpenVDB's reader first, on the invalid bool the
    // file holds: another refusal, naming the file too.)
    const std::string box = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/corrupt-huge-box.vdb";
    CHECK_THAT(loadErrorOf(box), Contains(box + ": grid 'density': "));
    // Two voxels further apart than the sparse grid's index reaches.
    const std::string apart = dir.file("apart.vdb");
    std::vector<float> two(70000, 0.0f);
    two.front() = two.back() = 0.5f;
    writeDensityGrid(apart, "density", {-5, 0, 0}, {70000, 1, 1}, two, 0.1, Vec3(0, 0, 0));
    CHECK_THAT(loadErrorOf(apart), Contains(apart + ": grid 'density': its active voxels span 70000 x 1 x 1 voxels: "
                                                     "more than 65536 on a side, the most spbpm holds"));

    std::string wrongName = loadErrorOf(valid, "smoke");
    CHECK_THAT(wrongName, Contains(valid + ": grid 'smoke': the file holds no grid of that name"));
    CHECK_THAT(wrongName, Contains("'density'"));
    CHECK(DensityGrid::load(valid, "density")->density(Vec3(1, 2, 3)) == Approx(0.07));
}

TEST_CASE("density grid: the checked-in smoke of scenes/smoke loads", "[density_grid]") {
    const std::string path = std::string(SPBPM_SOURCE_DIR) + "/scenes/smoke/smoke.vdb";
    auto grid = DensityGrid::load(path, "density");
    IndexCoord lo = grid->activeLower(), hi = grid->activeUpper();
    for (int a = 0; a < 3; ++a) REQUIRE(lo[a] <= hi[a]);
    float largest = 0;
    for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x) largest = std::max(largest, grid->voxels().voxel({x, y, z}));
    CHECK(largest > 0);
    CHECK(largest <= 1);
    // Sampled between the voxels over the whole active box, the density stays in [0, 1].
    float sampledMin = 1, sampledMax = 0;
    for (float z = float(lo[2]); z <= float(hi[2]); z += 0.7f)
        for (float y = float(lo[1]); y <= float(hi[1]); y += 0.7f)
            for (float x = float(lo[0]); x <= float(hi[0]); x += 0.7f) {
                const float d = grid->density(Vec3(x, y, z));
                sampledMin = std::min(sampledMin, d);
                sampledMax = std::max(sampledMax, d);
            }
    CHECK(sampledMin == 0);
    CHECK(sampledMax <= 1);
    CHECK(sampledMax > 0.5f);
}
