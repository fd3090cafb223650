// Participating media against closed forms: phase-function sampling against its
// pdf, free-flight sampling and transmittance estimators through a homogeneous
// slab (grey and chromatic) and a linear-ramp grid, majorants that bound the
// extinction, and the volumetric furnace for both integrators.
#include <catch2/catch.hpp>
#include <filesystem>
#include <numeric>
#include "chi_square.h"
#include "core/frame.h"
#include "core/warp.h"
#include "media/density_grid.h"
#include "media/grid_medium.h"
#include "media/homogeneous_medium.h"
#include "integrators/common/media_tracing.h"
#include "integrators/spbpm/backward_pass.h"
#include "integrators/spbpm/beam_kernel.h"
#include "media/tracking.h"
#include "render_check.h"
#include "core/scene_node.h"

using namespace spbpm;

namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr float kGs[] = {-0.95f, -0.6f, 0.0f, 0.3f, 0.95f};
const double kAlpha = chi2::sidakAlpha(0.01, 5);

/// Mean and standard error of n samples of f().
template <typename F>
test::Estimate meanOf(int n, F&& f) {
    double s = 0, s2 = 0;
    for (int i = 0; i < n; ++i) {
        double x = f();
        s += x;
        s2 += x * x;
    }
    double m = s / n;
    return {m, std::sqrt(std::max(0.0, s2 / n - m * m) / n)};
}

/// The per-channel means of n samples of an Rgb-valued f().
template <typename F>
std::array<test::Estimate, 3> channelMeans(int n, F&& f) {
    std::vector<Rgb> xs(n);
    for (Rgb& x : xs) x = f();
    std::array<test::Estimate, 3> out;
    for (int c = 0; c < 3; ++c) {
        int i = 0;
        out[c] = meanOf(n, [&] { return double(xs[i++][c]); });
    }
    return out;
}

}  // namespace

TEST_CASE("media: Henyey-Greenstein sampling matches its pdf", "[media][sampling]") {
    Vec3 wo = normalize(Vec3(0.3f, -0.5f, 0.8f));
    for (float g : kGs) {
        INFO("g = " << g);
        PhaseFunction phase(g);
        // Fine in cos theta (the lobe at g = 0.95 is 0.001 wide there), coarse in
        // phi, where p is constant.
        auto r = chi2::testDirections(
            1000000, Frame(-wo), -1,
            [&](Rng& rng) -> std::optional<Vec3> {
                float a = rng.uniform();
                return phase.sample(wo, {a, rng.uniform()});
            },
            [&](Vec3 wi) { return double(phase.pdf(wo, wi)); }, 7, 50, 4, 128);
        INFO(r.summary);
        CHECK(r.pValue > kAlpha);
    }
}

TEST_CASE("media: Henyey-Greenstein split at a clip is sampled with density below min(p, q) + above (p - q)+",
          "[media][sampling]") {
    // The phase clip's traced share (phase_mix.h): none is returned with
    // probability 1 - the density's integral, which the chi-square test's outside
    // cell expects.
    Vec3 wo = normalize(Vec3(0.3f, -0.5f, 0.8f));
    const PhaseFunction::Split weights[] = {{0, 0, 1}, {0, 0.3f, 0.8f}, {0, 1, 0}, {0, 1, 1}};
    for (float g : {-0.95f, 0.6f, 0.9f}) {
        for (double clip : {0.5, 4.0, 20.0}) {
            for (PhaseFunction::Split split : weights) {
                split.q = float(clip / (4 * kPiD));
                INFO("g = " << g << ", clip " << clip << ", below " << split.below << ", above " << split.above);
                PhaseFunction phase(g);
                auto r = chi2::testDirections(
                    300000, Frame(-wo), -1,
                    [&](Rng& rng) {
                        float a = rng.uniform(), b = rng.uniform();
                        return phase.sampleSplit(wo, split, {a, b}, rng.uniform());
                    },
                    [&](Vec3 wi) { return double(split.of(phase.pdf(wo, wi))); }, 7, 50, 4, 128);
                INFO(r.summary);
                CHECK(r.pValue > chi2::sidakAlpha(0.01, 36));
            }
        }
    }
}

TEST_CASE("media: the phase functions are normalized and g is the mean cosine", "[media][sampling]") {
    Vec3 wo(0, 0, 1);
    for (float g : kGs) {
        INFO("g = " << g);
        PhaseFunction phase(g);
        Rng rng(3);
        // Stratified in cos theta about the propagation direction -wo: integral and mean cosine.
        const int n = 200000;
        double integral = 0, meanCos = 0;
        for (int i = 0; i < n; ++i) {
            float z = -1 + 2 * (i + rng.uniform()) / n;
            Vec3 wi(std::sqrt(1 - z * z), 0, -z);  // cos(-wo, wi) = z
            double p = phase.eval(wo, wi) * 4 * kPiD / n;
            integral += p;
            meanCos += p * z;
        }
        CHECK(integral == Approx(1).epsilon(2e-3));
        CHECK(meanCos == Approx(g).margin(3e-3));
    }
}

TEST_CASE("media: tracking through a homogeneous slab matches exp(-sigma_t d)", "[media][tracking]") {
    const float d = 0.9f;
    const int n = 400000;
    Vec3 o(0, 0, 0), dir(0, 0, 1);
    SECTION("grey: delta tracking passes with probability T, collisions are exponential") {
        HomogeneousMedium m("slab", {Rgb(1.3f), Rgb(1.0f), {}}, PhaseFunction());
        Rng rng(1);
        double collided = 0, tSum = 0;
        auto passed = meanOf(n, [&] {
            Rgb beta(1);
            FreeFlight f = sampleFreeFlight(m, o, dir, d, rng, beta, [](float, float, Rgb) {});
            if (f.collided) {
                collided += 1;
                tSum += f.t;
            }
            return f.collided ? 0.0 : double(beta.g);
        });
        double T = std::exp(-1.3 * d);
        CHECK(test::sigmas(passed, T) < 4);
        // E[t | t < d] = 1/sigma - d T / (1 - T).
        CHECK(tSum / collided == Approx(1 / 1.3 - d * T / (1 - T)).epsilon(5e-3));
        auto ratio = meanOf(n, [&] { return double(ratioTrackingTransmittance(m, o, dir, d, rng).g); });
        CHECK(test::sigmas(ratio, T) < 4);
        CHECK(m.transmittance(o, dir, d, rng).g == Approx(T));
    }
    SECTION("chromatic: spectral tracking keeps every channel unbiased") {
        Rgb sigma(0.5f, 1.3f, 3.0f);
        HomogeneousMedium m("slab", {sigma, sigma * 0.7f, {}}, PhaseFunction());
        Rng rng(2);
        auto passed = channelMeans(n, [&] {
            Rgb beta(1);
            FreeFlight f = sampleFreeFlight(m, o, dir, d, rng, beta, [](float, float, Rgb) {});
            return f.collided ? Rgb(0) : beta;
        });
        // Collided: the weight there estimates sigma_t T(t) dt integrated, i.e. 1 - T(d).
        auto collided = channelMeans(n, [&] {
            Rgb beta(1);
            FreeFlight f = sampleFreeFlight(m, o, dir, d, rng, beta, [](float, float, Rgb) {});
            return f.collided ? beta : Rgb(0);
        });
        auto ratio = channelMeans(n, [&] { return ratioTrackingTransmittance(m, o, dir, d, rng); });
        for (int c = 0; c < 3; ++c) {
            double T = std::exp(-double(sigma[c]) * d);
            INFO("channel " << c << ": passed " << passed[c].mean << " +- " << passed[c].standardError << ", T " << T);
            CHECK(test::sigmas(passed[c], T) < 4);
            CHECK(test::sigmas(collided[c], 1 - T) < 4);
            CHECK(test::sigmas(ratio[c], T) < 4);
        }
    }
}

namespace {

/// A grid of density 0.1 i at voxel (i, j, k), i in [0, 20], j and k in [0, 10],
/// voxels of 0.05: along x at world coordinate X the density is 2 X.
std::string writeRampGrid() {
    std::string path = (std::filesystem::temp_directory_path() / "spbpm-test-ramp.vdb").string();
    std::vector<float> values(21 * 11 * 11);
    for (int k = 0; k < 11; ++k)
        for (int j = 0; j < 11; ++j)
            for (int i = 0; i < 21; ++i) values[size_t(i + 21 * (j + 11 * k))] = 0.1f * float(i);
    writeDensityGrid(path, "density", {0, 0, 0}, {21, 11, 11}, values, 0.05, Vec3(0), true);
    return path;
}

std::unique_ptr<Medium> rampMedium(float scale) {
    std::string yaml = "m: {type: vdb, file: " + writeRampGrid() + ", scale: " + std::to_string(scale) + "}\n";
    return createMedium("ramp", SceneNode::parse(yaml, "/tmp/ramp.yaml").child("m"));
}

}  // namespace

TEST_CASE("media: transmittance through a linear-ramp grid matches its closed form", "[media][tracking][vdb]") {
    // sigma_t = scale * 2 X along x, so tau over X in [0, L] is scale L^2.
    const float scale = 1.5f, L = 1.0f;
    auto m = rampMedium(scale);
    Vec3 o(0, 0.25f, 0.25f), dir(1, 0, 0);
    REQUIRE(m->at({0.5f, 0.25f, 0.25f}).sigmaT.r == Approx(scale * 2 * 0.5f));
    double T = std::exp(-double(scale) * L * L);
    Rng rng(4);
    const int n = 200000;
    auto ratio = meanOf(n, [&] { return double(m->transmittance(o, dir, L, rng).r); });
    auto delta = meanOf(n, [&] {
        Rgb beta(1);
        return sampleFreeFlight(*m, o, dir, L, rng, beta, [](float, float, Rgb) {}).collided ? 0.0 : 1.0;
    });
    INFO("T " << T << ", ratio " << ratio.mean << " +- " << ratio.standardError << ", delta " << delta.mean);
    CHECK(test::sigmas(ratio, T) < 4);
    CHECK(test::sigmas(delta, T) < 4);
}

TEST_CASE("media: through a sparse grid, ratio and delta tracking match the quadrature of its extinction", "[media][tracking][vdb]") {
    // A ball of thin noisy density and, 700 voxels on (empty nodes between them), a
    // sheet one voxel thick so dense that its bricks are refined to voxel cells
    // (its bound exceeds their mean by 60 a unit, 4.8 null collisions a crossing):
    // along rays through both, tracking must see exactly the optical depth that a
    // fine quadrature of sigma_t(x) sums, whatever the walk skips or refines.
    const std::string path = (std::filesystem::temp_directory_path() / "spbpm-test-sparse-tracking.vdb").string();
    Rng noise(9);
    std::vector<float> jitter(4096);
    for (float& j : jitter) j = 0.5f + noise.uniform();
    writeSparseDensityGrids(path, {{"density", [&](const VoxelSetter& set) {
        for (int z = -12; z <= 12; ++z)
            for (int y = -12; y <= 12; ++y) {
                for (int x = -12; x <= 12; ++x)
                    if (x * x + y * y + z * z <= 144) set({x, y, z}, 3.0f * jitter[size_t((x + 12) * 625 + (y + 12) * 25 + z + 12) % 4096]);
                set({700, y, z}, 40.0f * jitter[size_t((y + 12) * 25 + z + 12)]);
            }
    }, 0.01, Vec3(0)}});
    auto medium = createMedium("m", SceneNode::parse("m: {type: vdb, file: " + path + ", sigma_t: 2}\n", "/tmp/m.yaml").child("m"));
    Rng rng(10);
    for (int ray = 0; ray < 6; ++ray) {
        // From beside the first ball, through it and on through the second.
        const Vec3 o(-0.2f, 0.06f * (rng.uniform() - 0.5f), 0.06f * (rng.uniform() - 0.5f));
        const Vec3 target(7.0f, 0.06f * (rng.uniform() - 0.5f), 0.06f * (rng.uniform() - 0.5f));
        const float tMax = length(target - o) + 0.2f;
        const Vec3 d = (target - o) / length(target - o);
        double tau = 0;
        const int steps = 400000;  // 1/50 of a voxel
        for (int k = 0; k < steps; ++k) tau += medium->at(o + d * ((k + 0.5f) * tMax / steps)).sigmaT.r * (tMax / steps);
        const double T = std::exp(-tau);
        const int n = 40000;
        auto ratio = meanOf(n, [&] { return double(medium->transmittance(o, d, tMax, rng).r); });
        auto delta = meanOf(n, [&] {
            Rgb beta(1);
            return sampleFreeFlight(*medium, o, d, tMax, rng, beta, [](float, float, Rgb) {}).collided ? 0.0 : 1.0;
        });
        INFO("ray " << ray << ": tau " << tau << ", T " << T << ", ratio " << ratio.mean << " +- " << ratio.standardError
                    << ", delta " << delta.mean << " +- " << delta.standardError);
        REQUIRE(tau > 0.5);  // both balls are crossed
        CHECK(test::sigmas(ratio, T) < 4);
        CHECK(test::sigmas(delta, T) < 4);
        CHECK(ratio.standardError < 0.01 * T + 1e-3);
    }
    std::filesystem::remove(path);
}

TEST_CASE("media: an albedo grid multiplies the albedo where the density is, and its errors name its key", "[media][vdb]") {
    const std::string path = (std::filesystem::temp_directory_path() / "spbpm-test-albedo-grid.vdb").string();
    // The density 0.1 x over a 21 x 11 x 11 block of voxels of 0.05, alone in one file
    // and, in another, beside an albedo grid 0.9 - x / 40 placed by its own transform:
    // voxels of 0.025 from -0.025, a block of 44 x 24 x 24 over the same box.
    auto over = [](IndexCoord n, double step, double from, auto f) {
        return [=](const VoxelSetter& set) {
            for (int k = 0; k < n[2]; ++k)
                for (int j = 0; j < n[1]; ++j)
                    for (int i = 0; i < n[0]; ++i) set({i, j, k}, float(f((from + step * i) / 0.05)));
        };
    };
    const auto density = over({21, 11, 11}, 0.05, 0, [](double x) { return 0.1 * x; });
    writeSparseDensityGrids(path, {{"density", density, 0.05, Vec3(0)}});
    const std::string albedoPath = path + ".albedo.vdb";
    writeSparseDensityGrids(albedoPath, {{"density", density, 0.05, Vec3(0)},
                                         {"a", over({44, 24, 24}, 0.025, -0.025, [](double x) { return 0.9 - x / 40; }), 0.025, Vec3(-0.025f)}});
    auto medium = [](const std::string& yaml) { return createMedium("m", SceneNode::parse(yaml, "/tmp/m.yaml").child("m")); };
    auto plain = medium("m: {type: vdb, file: " + path + ", sigma_t: [2, 3, 4], albedo: [0.9, 0.5, 0.2]}\n");
    auto graded = medium("m: {type: vdb, file: " + albedoPath + ", albedo_grid: a, sigma_t: [2, 3, 4], albedo: [0.9, 0.5, 0.2]}\n");
    Rng rng(8);
    for (int n = 0; n < 500; ++n) {
        const Vec3 p(1.1f * rng.uniform() - 0.05f, 0.6f * rng.uniform() - 0.05f, 0.6f * rng.uniform() - 0.05f);
        const MediumCoefficients a = plain->at(p), b = graded->at(p);
        REQUIRE(a.sigmaT.r == b.sigmaT.r);
        REQUIRE(a.sigmaT.b == b.sigmaT.b);
        // Inside the voxels' box the albedo grid is linear in x: trilinear reproduces it.
        const float x = p.x / 0.05f;
        const bool inside = x >= 0 && x <= 20 && p.y >= 0 && p.y <= 0.5f && p.z >= 0 && p.z <= 0.5f;
        if (inside) {
            REQUIRE(b.sigmaS.r == Approx(a.sigmaS.r * (0.9 - x / 40)).epsilon(1e-4));
            REQUIRE(b.sigmaS.b == Approx(a.sigmaS.b * (0.9 - x / 40)).epsilon(1e-4));
        }
        REQUIRE(b.sigmaS.g <= a.sigmaS.g * (1 + 1e-5f));
    }
    try {
        medium("m: {type: vdb, file: " + path + ", albedo_grid: a}\n");
        FAIL("no error");
    } catch (const SceneError& e) {
        CHECK_THAT(e.what(), Catch::Matchers::Contains("albedo_grid") &&
                                 Catch::Matchers::Contains("grid 'a': the file holds no grid of that name"));
    }
    std::filesystem::remove(path);
    std::filesystem::remove(albedoPath);
}

TEST_CASE("media: the majorant pieces cover the ray in order and bound the extinction", "[media][tracking][vdb]") {
    std::string smoke = std::string(SPBPM_SOURCE_DIR) + "/scenes/smoke/smoke.vdb";
    std::string plume = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/mitsuba/plume.vol";
    std::unique_ptr<Medium> media[] = {
        rampMedium(3.0f),
        createMedium("smoke", SceneNode::parse("m: {type: vdb, file: " + smoke + ", scale: 8}\n", "/tmp/s.yaml").child("m")),
        // a .vol grid's cells, clamped to the faces of its box: turned, the box cuts the majorant cells
        createMedium("plume", SceneNode::parse("m: {type: vol, file: " + plume + ", scale: 5, transform: "
                                               "[{translate: [-0.7, -0.6, -0.5]}, {rotate: {axis: [1, 1, 0], angle: 30}}, {scale: 1.3}]}\n",
                                               "/tmp/p.yaml").child("m")),
    };
    for (const auto& m : media) {
        INFO("medium " << m->name());
        Rng rng(5);
        for (int ray = 0; ray < 2000; ++ray) {
            Vec3 o(-1 + 2 * rng.uniform(), -1 + 2 * rng.uniform(), -1 + 2 * rng.uniform());
            Vec3 d = sampleUniformSphere({rng.uniform(), rng.uniform()});
            float tMax = 3 * rng.uniform();
            MajorantIterator it = m->majorants(o, d, tMax);
            MajorantPiece piece;
            float last = -1;
            while (it.next(piece)) {
                REQUIRE(piece.t0 >= last - 1e-5f);
                REQUIRE(piece.t1 >= piece.t0);
                REQUIRE(piece.t1 <= tMax);
                last = piece.t1;
                for (int k = 0; k < 8; ++k) {
                    float t = piece.t0 + (piece.t1 - piece.t0) * rng.uniform();
                    REQUIRE(m->at(o + d * t).sigmaT.r <= piece.mu * (1 + 1e-5f) + 1e-6f);
                }
            }
            // Where no piece is, there is no medium: sample the whole ray.
            for (int k = 0; k < 16; ++k) {
                float t = tMax * rng.uniform();
                bool covered = false;
                MajorantIterator again = m->majorants(o, d, tMax);
                while (again.next(piece)) covered |= t >= piece.t0 && t <= piece.t1;
                if (!covered) REQUIRE(m->at(o + d * t).sigmaT.r == 0);
            }
        }
    }
}

namespace {

/// An albedo-1 medium sphere (behind a null boundary) under a uniform sky L:
/// scattering without absorption in a uniform radiance field leaves it uniform,
/// so every pixel sees L, through the sphere or not.
std::unique_ptr<Scene> volumetricFurnace(float g, float initialRadius = 0.5f, const std::string& render = "", int size = 16) {
    std::string text = R"(
camera: {fov: 30, look_at: {origin: [0, 0, 5], target: [0, 0, 0], up: [0, 1, 0]}}
film: {width: N, height: N}
materials: {bounds: {type: null}}
media: {cloud: {type: homogeneous, sigma_t: 2, albedo: 1, phase: {type: hg, g: G}}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: bounds, interior: cloud}
lights:
  - {type: constant, radiance: 1}
render: {max_depth: 1000, initial_radius: R}
)";
    for (int k = 0; k < 2; ++k) text.replace(text.find(": N"), 3, ": " + std::to_string(size));
    text.replace(text.find("g: G"), 4, "g: " + std::to_string(g));
    text.replace(text.find("initial_radius: R"), 17, "initial_radius: " + std::to_string(initialRadius));
    if (!render.empty()) text.replace(text.find("initial_radius"), 0, render + ", ");
    return Scene::fromText(text, "/tmp/spbpm-tests/volumetric-furnace.yaml");
}

}  // namespace

TEST_CASE("media: the volumetric furnace renders the sky everywhere, for every integrator", "[media][furnace]") {
    for (float g : {0.0f, 0.6f}) {
        auto scene = volumetricFurnace(g);
        for (const char* integrator : {"pt", "spbpm", "spbpm-mis"}) {
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = *kIntegratorNames.find(integrator);
            s.spbpm.method = ParallelMethod::Sync;  // the estimator's power, apart from how groups share maps on a tiny image
            auto result = test::renderBlocks(*scene, s, 512, 16);
            INFO(integrator << ", g " << g << ": mean " << result.whole.mean << " +- " << result.whole.standardError);
            CHECK(test::sigmas(result.whole, 1.0) < 4);
            CHECK(result.whole.standardError < 0.005);  // the check has power
        }
    }
}

TEST_CASE("media: the volumetric furnace with a phase clip: merged and path-traced halves sum to the sky", "[media][furnace]") {
    // g = 0.9 with the clip at 4 isotropic: the lobe above it all traced, a
    // quarter merged (the merge's heavy tail needs more iterations), and as the
    // pilot chooses.
    for (auto [share, iterations] : {std::pair{"phase_clip_merge: 0", 512}, std::pair{"phase_clip_merge: 0.25", 2048},
                                     std::pair{"phase_clip_merge: auto", 512}}) {
        auto scene = volumetricFurnace(0.9f, 0.5f, share);
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.spbpm.method = ParallelMethod::Sync;
        auto result = test::renderBlocks(*scene, s, iterations, 16);
        INFO(share << ": mean " << result.whole.mean << " +- " << result.whole.standardError);
        CHECK(test::sigmas(result.whole, 1.0) < 4);
        CHECK(result.whole.standardError < 0.005);
    }
}

TEST_CASE("media: the volumetric furnace at the default radius: kernels cut by the boundary lose no light", "[media][furnace][hard]") {
    // At the default initial radius 3 a volume photon's kernel is a good part
    // of the sphere's radius, and many photons lie within it of the boundary.
    // Dividing their beams by the whole disk makes the sphere 1.8 % dark here
    // (kernel_edges: false), and a support on one side of the photon alone made
    // it 2 % bright at its rim at 16 x 16 (beam_kernel.h), so every pixel that
    // sees the sphere counts. The
    // estimator's own bias, of second order in r (the scattered light is
    // concave in the ball: 0.5 % dark at 16 x 16), falls 16-fold at 64 x 64,
    // below what the check resolves.
    auto scene = volumetricFurnace(0.6f, 3.0f, "", 64);
    RenderSettings s = RenderSettings::ofScene(*scene);
    s.spbpm.method = ParallelMethod::Sync;
    // The sphere's image has a radius of 24.4 pixels: 64/2 tan(asin(1/5)) / tan(15 deg).
    const auto seesSphere = [](int x, int y) { return (x - 31.5) * (x - 31.5) + (y - 31.5) * (y - 31.5) < 24.0 * 24.0; };
    auto result = test::renderBlocks(*scene, s, 512, 16, seesSphere);
    INFO("mean " << result.whole.mean << " +- " << result.whole.standardError);
    CHECK(test::sigmas(result.whole, 1.0) < 4);
    CHECK(result.whole.standardError < 0.002);  // the check sees a 0.8 % bias
}

TEST_CASE("media: SPBPM and the volumetric path tracer agree on the fog box", "[media][agreement]") {
    auto scene = test::loadProjectScene("scenes/fog-box/scene.yaml", 48);
    test::checkIntegratorsAgree(*scene, 700, 350, 16, 48.0 / 256.0);  // the world radius of the full-size render
}

TEST_CASE("media: SPBPM and the volumetric path tracer agree on the OpenVDB smoke", "[media][agreement][vdb]") {
    auto scene = test::loadProjectScene("scenes/smoke/scene.yaml", 32);
    // 300 photon iterations: with 200 the image's power bound was met by 2 % in
    // one run and missed by 0.2 % in another (semisync's sharing varies its noise).
    test::checkIntegratorsAgree(*scene, 400, 300, 16, 32.0 / 256.0);  // the world radius of the full-size render
}

TEST_CASE("media: spbpm-mis and the volumetric path tracer agree on the fog box and the smoke", "[media][agreement][mis]") {
    auto fog = test::loadProjectScene("scenes/fog-box/scene.yaml", 48);
    test::checkIntegratorsAgree(*fog, 700, 350, 16, 48.0 / 256.0, {}, IntegratorType::SpbpmMis);
    // 260 iterations of spbpm-mis: with 200 the image's power bound was missed by
    // 0.8 % in one run (0.00128 for 0.00127) and met in others.
    auto smoke = test::loadProjectScene("scenes/smoke/scene.yaml", 32);
    test::checkIntegratorsAgree(*smoke, 400, 260, 16, 32.0 / 256.0, {}, IntegratorType::SpbpmMis);
}

TEST_CASE("media: touching and nested boundaries switch media where they should", "[media][boundaries]") {
    // Cubes A = [-1, 0] x [-0.5, 0.5]^2 (sigma 1) and B = [0, 1] x [-0.5, 0.5]^2
    // (sigma 3) share the face x = 0; a sphere of radius 0.2 (sigma 5) sits inside B
    // with B's medium outside it.
    auto scene = Scene::fromText(R"(
camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}
materials: {bounds: {type: null}}
media:
  a: {type: homogeneous, sigma_t: 1}
  b: {type: homogeneous, sigma_t: 3}
  s: {type: homogeneous, sigma_t: 5}
shapes:
  - {type: cube, material: bounds, interior: a, transform: [{translate: [-0.5, 0, 0]}, {scale: 0.5}]}
  - {type: cube, material: bounds, interior: b, transform: [{translate: [0.5, 0, 0]}, {scale: 0.5}]}
  - {type: sphere, center: [0.5, 0, 0], radius: 0.2, material: bounds, interior: s, exterior: b}
)", "/tmp/spbpm-tests/touching.yaml");
    Rng rng(1);
    uint64_t rays = 0;
    for (float y : {0.0f, 0.013f, -0.021f}) {
        for (float direction : {1.0f, -1.0f}) {
            INFO("y " << y << ", direction " << direction);
            Vec3 o(-2 * direction, y, 0.0137f);
            Rgb T(1);
            auto hit = traceTransmittance(*scene, Ray{o, Vec3(direction, 0, 0), 4}, nullptr, rng, T, rays);
            REQUIRE_FALSE(hit);
            double chord = 2 * std::sqrt(0.04 - y * y - 0.0137 * 0.0137);  // through the sphere
            CHECK(T.r == Approx(std::exp(-(1.0 * 1 + 3.0 * (1 - chord) + 5.0 * chord))).epsilon(1e-4));
        }
    }
}

TEST_CASE("media: SPBPM and the path tracer agree with the camera and a light inside chromatic fog",
          "[media][agreement]") {
    // Chromatic extinction exercises spectral tracking in every estimator. The
    // point light sits in a bubble of vacuum in the fog: with fog right up to it,
    // the path tracer's light sampling from collisions at distance r weighs 1/r^2,
    // whose variance diverges, so 2000 iterations ran 9 % low in the light's
    // block with a standard error that could not tell (every build, on a quiet
    // machine: the comparison's semisync noise decided whether it passed).
    auto scene = Scene::fromText(R"(
camera: {fov: 60, medium: fog, look_at: {origin: [0, 0.2, 1.5], target: [0, -0.5, 0], up: [0, 1, 0]}}
film: {width: 24, height: 24}
materials: {bounds: {type: null}, grey: {type: diffuse, reflectance: 0.7}}
media: {fog: {type: homogeneous, sigma_t: [0.3, 0.6, 1.2], albedo: [0.9, 0.8, 0.7], phase: {type: hg, g: 0.4}}}
shapes:
  - {type: cube, material: bounds, interior: fog, transform: [{scale: 2}]}
  - {type: sphere, center: [0.3, 0.4, 0], radius: 0.1, material: bounds, exterior: fog}
  - {type: rectangle, material: grey, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
lights:
  - {type: point, position: [0.3, 0.4, 0], intensity: 2}
render: {max_depth: 64, initial_radius: 1}
)", "/tmp/spbpm-tests/chromatic-fog.yaml");
    // 8 x 8 blocks of a 24 x 24 film: a 12 % bias in a block fails. The
    // iterations leave the image's bound a 12 % margin (1500 and 750 met it by 2 %
    // in one run and missed it by 2 % in another: semisync's maps are shared as
    // the threads' timing falls).
    test::checkIntegratorsAgree(*scene, 2000, 1200, 8, 1, test::Power{0.0075, 0.03});
    // spbpm-mis: its merges and the paths that go on share the light of the point
    // light (N and M only) and of every collision in the fog.
    test::checkIntegratorsAgree(*scene, 2000, 1200, 8, 1, test::Power{0.0075, 0.03}, IntegratorType::SpbpmMis);
}

TEST_CASE("media: declaring a medium that no shape uses changes nothing", "[media][boundaries]") {
    // The media code path (taken once a scene has media) must see what the plain
    // one sees: here light from an area light through a null cube, where a shadow
    // ray re-aimed after each crossing still ends just short of the light.
    std::string scene = R"(
camera: {fov: 40, look_at: {origin: [0, 2, 3], target: [0, -1, 0], up: [0, 1, 0]}}
film: {width: 8, height: 8}
materials: {bounds: {type: null}, grey: {type: diffuse, reflectance: 0.5}}
shapes:
  - {type: cube, material: bounds, transform: [{translate: [0, 0.25, 0]}, {scale: [0.8, 0.45, 0.8]}]}
  - {type: rectangle, emission: 5, material: grey, transform: [{translate: [0, 0.99, 0.01]}, {rotate: {axis: [1, 0, 0], angle: 90}}, {scale: [0.23, 0.19, 0.19]}]}
  - {type: rectangle, material: grey, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}
)";
    auto plain = Scene::fromText(scene, "/tmp/spbpm-tests/plain.yaml");
    auto withMedia = Scene::fromText(scene + "media: {unused: {type: homogeneous, sigma_t: 1}}\n", "/tmp/spbpm-tests/media.yaml");
    for (const char* integrator : {"pt", "spbpm"}) {
        RenderSettings s = RenderSettings::ofScene(*plain);
        s.integrator = *kIntegratorNames.find(integrator);
        s.spbpm.method = ParallelMethod::Sync;  // deterministic: semisync's sharing depends on timing
        double a = test::renderBlocks(*plain, s, 16, 8).whole.mean, b = test::renderBlocks(*withMedia, s, 16, 8).whole.mean;
        INFO(integrator << ": " << a << " without media, " << b << " with");
        CHECK(b == Approx(a).epsilon(1e-5));
    }
}

namespace {

/// A closed room whose walls emit Le = 1 on both sides and reflect with albedo
/// 0.5, filled with albedo-1 fog whose boundary is the walls themselves: the
/// radiance is Le / (1 - rho) = 2 everywhere, whatever the phase function
/// (uniform isotropic radiance is unchanged by scattering without absorption).
const char* kFoggyRoom = R"(
camera: {fov: 70, look_at: {origin: [0.3, -0.2, 0.6], target: [-0.4, -0.5, -1], up: [0, 1, 0]}, medium: fog}
film: {width: 16, height: 16}
materials: {wall: {type: diffuse, reflectance: 0.5}}
media: {fog: {type: homogeneous, sigma_t: 3, albedo: 1, phase: {type: hg, g: 0.5}}}
shapes:
  - {type: cube, material: wall, emission: 1, two_sided: true, interior: fog}
render: {max_depth: 1000}
)";

}  // namespace

TEST_CASE("media: an emitter that bounds a medium emits into the medium of the side it emits from", "[media][boundaries]") {
    auto scene = Scene::fromText(kFoggyRoom, "/tmp/spbpm-tests/foggy-room.yaml");
    REQUIRE(scene->lights.size() == 1);
    const Light& walls = *scene->lights[0];
    const Medium* fog = scene->cameraMedium;
    REQUIRE(fog != nullptr);
    Rng rng(3);
    int inward = 0, outward = 0;
    for (int i = 0; i < 4000; ++i) {
        auto e = walls.sampleEmission({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, {rng.uniform(), 0.5f});
        if (!e) continue;
        REQUIRE(e->medium.has_value());
        // The cube is [-1, 1]^3: o lies just off a face, whose axis is o's largest
        // coordinate; a ray into the room runs against that coordinate's sign.
        const int axis = std::abs(e->o.x) > std::abs(e->o.y) ? (std::abs(e->o.x) > std::abs(e->o.z) ? 0 : 2)
                                                               : (std::abs(e->o.y) > std::abs(e->o.z) ? 1 : 2);
        const bool intoRoom = e->d[axis] * e->o[axis] < 0;
        CHECK(*e->medium == (intoRoom ? fog : nullptr));
        ++(intoRoom ? inward : outward);
    }
    CHECK(inward > 1800);  // both sides emit, half each
    CHECK(outward > 1800);
}

TEST_CASE("media: a closed room of emitting walls filled with albedo-1 fog renders Le / (1 - rho)", "[media][furnace][hard]") {
    auto scene = Scene::fromText(kFoggyRoom, "/tmp/spbpm-tests/foggy-room.yaml");
    // Before the fix of each, SPBPM rendered 0.52 of the answer (forward rays
    // from the walls started outside the fog) and then 2.0 +- 2.1 over 2000
    // iterations (fireflies of volume photons near the camera).
    for (auto [integrator, iterations] : {std::pair{"pt", 800}, std::pair{"spbpm", 3000}}) {
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.integrator = *kIntegratorNames.find(integrator);
        s.spbpm.method = ParallelMethod::Sync;
        auto result = test::renderBlocks(*scene, s, iterations, 16);
        INFO(integrator << ": mean " << result.whole.mean << " +- " << result.whole.standardError);
        CHECK(test::sigmas(result.whole, 2.0) < 4);
        CHECK(result.whole.standardError < 0.0125 * 2.0);  // the check sees a 5 % bias
    }
}

TEST_CASE("media: a volume photon's kernel is the footprint at its distance, or at one mean free path if nearer",
          "[media][photonmap]") {
    // A camera inside fog of mean free path 0.1, in a room of radius ~17: the
    // kernel of a collision nearer than 0.1 is the footprint at 0.1, so that the
    // ever smaller kernels near the camera cannot make an iteration's variance
    // infinite.
    auto scene = Scene::fromText(R"(
camera: {fov: 40, look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0]}, medium: fog}
film: {width: 32, height: 32}
media: {fog: {type: homogeneous, sigma_t: 10, albedo: 1}}
shapes:
  - {type: cube, emission: 1, two_sided: true, interior: fog, transform: [{scale: 10}]}
)", "/tmp/spbpm-tests/fog-footprint.yaml");
    const RenderSettings s = RenderSettings::ofScene(*scene);
    const BackwardPass pass(*scene, s, s.spbpm);
    std::vector<uint32_t> pixels(32 * 32);
    std::iota(pixels.begin(), pixels.end(), 0u);
    RayCounts counts;
    const auto result = pass.trace(pixels, 0, 1.0, {}, {}, counts);
    REQUIRE(result.volumePhotons.size() > 900);
    const double perDistance = scene->camera.pixelAngle() * s.spbpm.initialRadiusPixels;
    int near = 0;
    for (const VolumePhoton& photon : result.volumePhotons) {
        const double distance = length(photon.p), expected = perDistance * std::max(distance, 0.1);
        near += distance < 0.1;
        CHECK(std::sqrt(photon.radius2) == Approx(expected).epsilon(1e-4));
    }
    CHECK(near > 50);  // about 1 - exp(-1) of them lie nearer than one mean free path
}

TEST_CASE("media: the part of a beam's disk in the photon's support, cut by one plane or several", "[media][photonmap]") {
    // Against counting points drawn uniformly on the disk, which must also be
    // the points inKernelSupport keeps.
    Rng rng(5);
    const float r = 0.3f;
    for (int planes = 1; planes <= KernelBoundary::kMaxPlanes; ++planes)
        for (int trial = 0; trial < 20; ++trial) {
            KernelBoundary boundary;
            for (int i = 0; i < planes; ++i)
                boundary.planes[boundary.count++] = {sampleUniformSphere(rng.uniform2D()), r * rng.uniform()};
            const Vec3 w = sampleUniformSphere(rng.uniform2D());
            const Frame disk(w);
            constexpr int kPoints = 20000;
            int inside = 0;
            for (int i = 0; i < kPoints; ++i) {
                const Vec2 u = sampleUniformDisk(rng.uniform2D());
                inside += inKernelSupport(boundary, r * r, disk.toWorld({r * u.x, r * u.y, 0}));
            }
            const double expected = double(inside) / kPoints, sigma = std::sqrt(expected * (1 - expected) / kPoints);
            INFO(planes << " planes, the first at " << boundary.planes[0].distance / r << " r, n.w " << dot(boundary.planes[0].n, w));
            CHECK(std::abs(kernelInsideFraction(boundary, r * r, w) - expected) < 4 * sigma + 1e-4);
        }
    const KernelBoundary throughCentre{{KernelPlane{Vec3(0, 0, 1), 0}}, 1};
    // A plane through the centre keeps the strip [-r/10, 0] ...
    const double strip = (std::asin(0.1) + 0.1 * std::sqrt(0.99)) / M_PI;
    CHECK(kernelInsideFraction(throughCentre, r * r, Vec3(1, 0, 0)) == Approx(strip).epsilon(1e-5));
    CHECK(kernelInsideFraction(throughCentre, r * r, Vec3(0, 0, 1)) == 1);  // ... none where the disk lies parallel to it
    // One at r/2 the strip [-r/2, r/2]: what lies beyond either chord goes.
    const KernelBoundary half{{KernelPlane{Vec3(0, 0, 1), 0.5f * r}}, 1};
    CHECK(kernelInsideFraction(half, r * r, Vec3(1, 0, 0)) == Approx(1 - 2 * (std::acos(0.5) - 0.5 * std::sqrt(0.75)) / M_PI).epsilon(1e-5));
    CHECK(kernelInsideFraction({}, r * r, Vec3(1, 0, 0)) == 1);  // no boundary
}

TEST_CASE("media: a volume photon's support is cut by every surface within r that beams do not cross", "[media][photonmap]") {
    // Fog in [-1, 1]^3 bounded by null faces to vacuum, within it a sphere of
    // other fog (beams end at the cube's faces, not at the sphere) and an
    // opaque ball.
    auto scene = Scene::fromText(R"(
camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}
materials: {bounds: {type: null}, grey: {type: diffuse}}
media: {fog: {type: homogeneous, sigma_t: 1}, denser: {type: homogeneous, sigma_t: 4}}
shapes:
  - {type: cube, material: bounds, interior: fog}
  - {type: sphere, center: [0.5, 0.5, 0], radius: 0.2, material: bounds, interior: denser, exterior: fog}
  - {type: sphere, center: [-0.5, 0.5, 0], radius: 0.2, material: grey, interior: fog, exterior: fog}
)", "/tmp/spbpm-tests/kernel-boundary.yaml");
    const Medium* fog = scene->mediumAt(Vec3(0, 0, 0));
    REQUIRE(fog != nullptr);
    std::vector<NearbyPrimitive> nearby;
    const auto planesAt = [&](Vec3 p) { return kernelBoundary(*scene, p, fog, 0.2f, nearby); };
    // A face: one plane (its two triangles one plane), at the photon's distance.
    const KernelBoundary face = planesAt(Vec3(0.1f, -0.93f, 0.2f));
    REQUIRE(face.count == 1);
    CHECK(face.planes[0].distance == Approx(0.07).margin(1e-4));
    CHECK(face.planes[0].n.y == Approx(-1).margin(1e-5));
    // A face met at a slant from the photon's own frame (what six probes missed).
    const KernelBoundary slant = planesAt(Vec3(0.3f, 0.3f, -0.85f));
    REQUIRE(slant.count == 1);
    CHECK(slant.planes[0].distance == Approx(0.15).margin(1e-4));
    // An edge and a corner: the faces' planes, nearest first.
    const KernelBoundary edge = planesAt(Vec3(0.95f, -0.9f, 0));
    REQUIRE(edge.count == 2);
    CHECK(edge.planes[0].n.x == Approx(1).margin(1e-5));
    CHECK(edge.planes[1].n.y == Approx(-1).margin(1e-5));
    CHECK(planesAt(Vec3(0.9f, 0.92f, -0.94f)).count == 3);
    // The opaque ball, from outside: the plane touching it nearest the photon.
    const KernelBoundary ball = planesAt(Vec3(-0.5f, 0.5f, 0.3f));
    REQUIRE(ball.count == 1);
    CHECK(ball.planes[0].distance == Approx(0.1).margin(1e-4));
    CHECK(ball.planes[0].n.z == Approx(-1).margin(1e-5));
    CHECK(planesAt(Vec3(0.5f, 0.5f, 0.25f)).count == 0);  // only the sphere of denser fog
    CHECK(planesAt(Vec3(0, 0, 0)).count == 0);            // nothing within r
}

TEST_CASE("media: inside a ball of fog the support keeps to the ball", "[media][photonmap]") {
    // The plane across the radius at h = (R^2 - D^2 - r^2) / 2D: every point of
    // the disk on the photon's side of it lies in the ball.
    auto scene = Scene::fromText(R"(
camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}
materials: {bounds: {type: null}}
media: {fog: {type: homogeneous, sigma_t: 1}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: bounds, interior: fog}
)", "/tmp/spbpm-tests/kernel-ball.yaml");
    const Medium* fog = scene->mediumAt(Vec3(0, 0, 0));
    REQUIRE(fog != nullptr);
    std::vector<NearbyPrimitive> nearby;
    const float r = 0.3f;
    const KernelBoundary b = kernelBoundary(*scene, Vec3(0, 0.8f, 0), fog, r, nearby);
    REQUIRE(b.count == 1);
    CHECK(b.planes[0].n.y == Approx(1).margin(1e-6));
    CHECK(b.planes[0].distance == Approx((1 - 0.64 - 0.09) / 1.6).margin(1e-5));
    Rng rng(3);
    for (int i = 0; i < 10000; ++i) {
        const Vec3 offset = sampleUniformSphere(rng.uniform2D()) * (r * std::cbrt(rng.uniform()));
        if (inKernelSupport(b, r * r, offset)) CHECK(length(Vec3(0, 0.8f, 0) + offset) < 1);
    }
    CHECK(kernelBoundary(*scene, Vec3(0, 0.5f, 0), fog, r, nearby).count == 0);  // the ball farther than r
}

namespace {

/// An emitting floor (z = -1, [-2, 2]^2, both sides) with a block of fog lying
/// on it: the fog's null boundary [-1, 1]^2 x [-1, -0.4] has its bottom face on
/// the floor, 1e-6 above it (less than a ray's offset), as an exported scene
/// may have it.
const char* kFogOnFloor = R"(
camera: {look_at: {origin: [0, -5, 3], target: [0, 0, 0], up: [0, 0, 1]}}
materials: {floor: {type: diffuse, reflectance: 0.5}, bounds: {type: null}}
media: {fog: {type: homogeneous, sigma_t: 2}}
shapes:
  - {name: floor, type: rectangle, material: floor, emission: 1, two_sided: true, transform: [{translate: [0, 0, -1]}, {scale: 2}]}
  - {name: fog, type: cube, material: bounds, interior: fog, transform: [{translate: [0, 0, -0.699999]}, {scale: [1, 1, 0.3]}]}
)";

}  // namespace

TEST_CASE("media: a ray inside fog lying on the floor meets the floor, not the fog's coincident face", "[media][boundaries]") {
    auto scene = Scene::fromText(kFogOnFloor, "/tmp/spbpm-tests/fog-on-floor.yaml");
    const Shape& floor = scene->shapes[0];
    Rng rng(5);
    uint64_t rays = 0;
    int floorHits = 0;
    for (int i = 0; i < 2000; ++i) {
        // from inside the fog, down at the floor at every angle
        Vec3 o{1.8f * rng.uniform() - 0.9f, 1.8f * rng.uniform() - 0.9f, 0.5f * rng.uniform() - 0.95f};
        Vec3 d = normalize(Vec3{rng.uniform() - 0.5f, rng.uniform() - 0.5f, -1});
        auto hit = scene->geometry->intersect(Ray{o, d});
        REQUIRE(hit);
        if (hit->shape == &floor) ++floorHits;
        else CHECK(std::abs(hit->p.z + 1) > 1e-3f);  // a side face, not the bottom
        // and the medium walk scatters on the floor rather than leaving the room
        Rgb T(1);
        auto surface = traceTransmittance(*scene, Ray{o, d}, scene->mediumAt(o), rng, T, rays);
        REQUIRE(surface);
        CHECK(surface->shape == &floor);
    }
    CHECK(floorHits > 1500);
}

TEST_CASE("media: forward rays from an emitter partly under fog start in the medium where they leave it", "[media][boundaries]") {
    auto scene = Scene::fromText(kFogOnFloor, "/tmp/spbpm-tests/fog-on-floor.yaml");
    const Light& floor = *scene->lights[0];
    const Medium* fog = scene->media[0].get();
    CHECK(floor.mediumVaries);
    // points inside the fog, just above the floor and beside its walls
    CHECK(scene->mediumAt({0.3f, 0.2f, -1 + 1e-5f}) == fog);
    CHECK(scene->mediumAt({0.999f, 0.2f, -0.5f}) == fog);
    CHECK(scene->mediumAt({1.001f, 0.2f, -0.5f}) == nullptr);
    Rng rng(6);
    int inFog = 0, total = 0;
    for (int i = 0; i < 4000; ++i) {
        auto e = floor.sampleEmission({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, {rng.uniform(), 0.5f});
        if (!e) continue;
        ++total;
        const bool under = std::abs(e->o.x) < 1 && std::abs(e->o.y) < 1 && e->o.z > -1;
        CHECK(scene->emissionMedium(floor, *e) == (under ? fog : nullptr));
        inFog += under;
    }
    CHECK(inFog > total / 10);  // a quarter of the floor, its upper side: 1/8 of the samples
}
