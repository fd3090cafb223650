// Closed rooms whose answer is known exactly: every surface emits Le = 1 on both
// sides and reflects diffusely with albedo 0.5, so the radiance is
// Le / (1 - rho) = 2 everywhere, on every wall, along every ray, at every edge and
// corner; and it stays so with a medium of albedo 1 inside, whatever its phase
// function, since scattering without absorption leaves uniform isotropic radiance
// as it is. The rooms (tests/scenes/rooms/) put in view what biases a photon
// estimator: edges and corners, a box standing on the floor, a thin partition, an
// L-shaped room's re-entrant edge, a sphere resting on the floor, fog that fills
// the room (its boundary the walls), floats in it, lies on the floor, or comes
// from an OpenVDB grid, with g from -0.9 to 0.9; the camera inside; the path
// tracer and SPBPM with each parallel method. Media that absorb and emit
// sigma_a Le with Le = 2 keep the answer too (they are in equilibrium with it):
// a homogeneous block, and an OpenVDB grid whose density varies while its
// emission grid holds Le = 2 wherever there is density. Each run bounds the image mean
// and every 16 x 16 block to 4 standard errors, and the standard errors
// themselves, so that a bias of 1 % over the image and of 3 % in a block fails (surfaces'
// blocks have standard errors near 0.15 %: there a 0.6 % bias fails).
#include <catch2/catch.hpp>
#include "media/density_grid.h"
#include "render_check.h"
#include "temp_dir.h"

using namespace spbpm;

namespace {

constexpr double kAnswer = 2.0;

struct RoomRun {
    const char* room;              // tests/scenes/rooms/ROOM.yaml
    IntegratorType integrator;
    ParallelMethod method;
    int threads;
    int iterations, perEstimate;   // iterations in all, and per estimate (film)
    double phaseClip = 4;          // render.phase_clip: 0 is the paper's estimator
    PathSampler sampler = PathSampler::Independent;
};

constexpr auto PT = IntegratorType::PathTracer, SPBPM = IntegratorType::Spbpm, MIS = IntegratorType::SpbpmMis;
constexpr auto Sync = ParallelMethod::Sync, Async = ParallelMethod::Async, SemiSync = ParallelMethod::SemiSync;

void checkRoom(const RoomRun& run, const Scene& scene);

void checkRoom(const RoomRun& run) {
    checkRoom(run, *test::loadProjectScene(std::string("tests/scenes/rooms/") + run.room + ".yaml", 32));
}

void checkRoom(const RoomRun& run, const Scene& scene) {
    RenderSettings s = RenderSettings::ofScene(scene);
    s.integrator = run.integrator;
    s.spbpm.method = run.method;
    s.threads = run.threads;
    s.spbpm.phaseClip = run.phaseClip;
    s.sampler = run.sampler;
    auto result = test::renderBlocks(scene, s, run.iterations, 16, {}, std::nullopt, run.perEstimate);
    INFO(run.room << ", " << kIntegratorNames.name(run.integrator) << ", " << kParallelMethodNames.name(run.method)
                  << " on " << run.threads << " threads, phase clip " << run.phaseClip << ", "
                  << kPathSamplerNames.name(run.sampler) << ": mean " << result.whole.mean << " +- "
                  << result.whole.standardError);
    CHECK(test::sigmas(result.whole, kAnswer) < 4);
    CHECK(result.whole.standardError < 0.0025 * kAnswer);  // a 1 % bias is 4 standard errors
    for (size_t b = 0; b < result.blocks.size(); ++b) {
        const test::Estimate& e = result.blocks[b];
        INFO("block " << b << ": " << e.mean << " +- " << e.standardError);
        CHECK(test::sigmas(e, kAnswer) < 4);
        CHECK(e.standardError < 0.0075 * kAnswer);  // a 3 % bias is 4 standard errors
    }
}

}  // namespace

TEST_CASE("exact rooms: surfaces, every integrator and method", "[exact]") {
    for (const RoomRun& run : {
             RoomRun{"box", PT, Sync, 2, 256, 1},
             RoomRun{"box", SPBPM, Sync, 2, 512, 1},
             RoomRun{"box", SPBPM, SemiSync, 2, 512, 8},
             RoomRun{"boxes", PT, Sync, 2, 256, 1},
             RoomRun{"boxes", SPBPM, Sync, 2, 512, 1},
             RoomRun{"boxes", SPBPM, Async, 2, 512, 8},
             RoomRun{"partition", PT, Sync, 2, 256, 1},
             RoomRun{"partition", SPBPM, Sync, 2, 512, 1},
             RoomRun{"partition", SPBPM, Async, 2, 512, 8},
             RoomRun{"l-room", PT, Sync, 2, 256, 1},
             RoomRun{"l-room", SPBPM, Sync, 2, 512, 1},
             RoomRun{"l-room", SPBPM, SemiSync, 2, 512, 8},
             RoomRun{"sphere-in-box", PT, Sync, 2, 256, 1},
             RoomRun{"sphere-in-box", SPBPM, Sync, 2, 512, 1},
         })
        checkRoom(run);
}

TEST_CASE("exact rooms: albedo-1 media, every integrator and method", "[exact][media]") {
    for (const RoomRun& run : {
             RoomRun{"fog-filled", PT, Sync, 2, 256, 1},
             RoomRun{"fog-filled", SPBPM, Sync, 2, 512, 1},
             RoomRun{"fog-filled", SPBPM, SemiSync, 2, 512, 8},
             RoomRun{"fog-inside", PT, Sync, 2, 256, 1},
             RoomRun{"fog-inside", SPBPM, Sync, 2, 3072, 1, 0},
             RoomRun{"fog-inside", SPBPM, SemiSync, 2, 512, 8},
             RoomRun{"fog-touching", PT, Sync, 2, 256, 1},
             RoomRun{"fog-touching", SPBPM, Async, 2, 4608, 8, 0},
             RoomRun{"fog-touching", SPBPM, Sync, 2, 512, 1},
             RoomRun{"vdb-fog", PT, Sync, 2, 256, 1},
             RoomRun{"vdb-fog", SPBPM, SemiSync, 2, 512, 8},
         })
        checkRoom(run);
}

TEST_CASE("exact rooms: spbpm-mis, surfaces and albedo-1 media, every method", "[exact][media][mis]") {
    for (const RoomRun& run : {
             RoomRun{"box", MIS, Sync, 2, 256, 1},
             RoomRun{"boxes", MIS, Async, 2, 256, 8},
             RoomRun{"partition", MIS, SemiSync, 2, 256, 8},
             RoomRun{"l-room", MIS, Sync, 2, 256, 1},
             RoomRun{"sphere-in-box", MIS, SemiSync, 2, 256, 8},
             RoomRun{"fog-filled", MIS, Sync, 2, 256, 1},
             RoomRun{"fog-inside", MIS, SemiSync, 2, 256, 8},
             RoomRun{"fog-touching", MIS, Sync, 2, 256, 1},
             RoomRun{"vdb-fog", MIS, Async, 2, 256, 8},
         })
        checkRoom(run);
}

TEST_CASE("exact rooms: stratified camera paths, every integrator", "[exact][media][stratified]") {
    // A pixel's iterations are stratified, not independent: the standard error
    // from their spread is that of independent iterations, which overstates the
    // stratified mean's (test_stratified_sequence.cpp measures the gain), so a
    // bias of 4 of them still fails.
    constexpr auto Stratified = PathSampler::Stratified;
    for (const RoomRun& run : {
             RoomRun{"box", PT, Sync, 2, 256, 1, 4, Stratified},
             RoomRun{"box", SPBPM, Sync, 2, 512, 1, 4, Stratified},
             RoomRun{"boxes", MIS, Async, 2, 256, 8, 4, Stratified},
             RoomRun{"fog-filled", PT, Sync, 2, 256, 1, 4, Stratified},
             RoomRun{"fog-filled", SPBPM, SemiSync, 2, 512, 8, 4, Stratified},
             RoomRun{"fog-touching", MIS, Sync, 2, 256, 1, 4, Stratified},
             RoomRun{"glowing-fog", PT, Sync, 2, 256, 1, 4, Stratified},
         })
        checkRoom(run);
}

TEST_CASE("exact rooms: media that absorb and emit in equilibrium, every integrator", "[exact][media][emission]") {
    for (const RoomRun& run : {
             RoomRun{"glowing-fog", PT, Sync, 2, 256, 1},
             RoomRun{"glowing-fog", SPBPM, SemiSync, 2, 512, 8},
             RoomRun{"glowing-fog", MIS, Sync, 2, 256, 1},
         })
        checkRoom(run);

    // The grid: a density that varies over voxels [0, 20)^3 (voxel size 0.05),
    // its emission grid 1 over one voxel more on every side, so that Le = 2 *
    // 1 wherever trilinear interpolation gives the density a value.
    test::TempDir dir;
    const std::string path = dir.file("glow.vdb");
    writeSparseDensityGrids(path, {{"density", [](const VoxelSetter& set) {
                                        for (int z = 0; z < 20; ++z)
                                            for (int y = 0; y < 20; ++y)
                                                for (int x = 0; x < 20; ++x) set({x, y, z}, 0.5f + 0.5f * std::sin(0.7f * float(x + 2 * y)) * std::cos(0.5f * float(z)));
                                    }, 0.05, Vec3(-0.5f)},
                                   {"e", [](const VoxelSetter& set) {
                                        for (int z = -1; z <= 20; ++z)
                                            for (int y = -1; y <= 20; ++y)
                                                for (int x = -1; x <= 20; ++x) set({x, y, z}, 1.0f);
                                    }, 0.05, Vec3(-0.5f)}});
    const std::string room = test::readText(std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/rooms/glowing-fog.yaml");
    const std::string grid = std::regex_replace(room, std::regex("\\{type: homogeneous[^}]*\\}\\}"),
                                                "{type: vdb, file: " + path + ", sigma_t: 6, albedo: 0.5, emission_grid: e, emission: 2, phase: {type: hg, g: -0.3}}");
    REQUIRE(grid != room);
    auto scene = Scene::fromText(grid, std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/rooms/glowing-grid.yaml");
    for (const RoomRun& run : {
             RoomRun{"glowing-grid", PT, Sync, 2, 256, 1},
             RoomRun{"glowing-grid", SPBPM, Async, 2, 512, 8},
             RoomRun{"glowing-grid", MIS, SemiSync, 2, 256, 8},
         })
        checkRoom(run, *scene);
}
