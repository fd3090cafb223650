// The phase clip's mix (integrators/spbpm/phase_mix.h): the share of the phase
// function above the clip that volume photons merge, chosen from a pilot's
// moments, against closed forms and against scenes whose better estimator is known.
#include <catch2/catch.hpp>
#include "integrators/render_settings.h"
#include "integrators/spbpm/phase_mix.h"
#include "render_check.h"

using namespace spbpm;

namespace {

/// Moments of the part above the clip alone: the merge's variance V, the
/// estimates' product I^2 and the traced second moment S.
PhaseMixMoments above(double V, double I2, double S) {
    PhaseMixMoments m;
    m.mergeCovariance[1][1] = V;
    m.product[1][1] = I2;
    m.tracedSquare[1] = S;
    m.photons = 10;
    return m;
}

}  // namespace

TEST_CASE("phase mix: the shares minimize the variance, and fall as the radius shrinks", "[media][phase_mix]") {
    // For the part above the clip alone,
    // E[E^2](lambda) = lambda^2 (V + I^2) + 2 lambda (1 - lambda) I^2 + (1 - lambda) S,
    // minimal at (S - 2 I^2) / (2 (V - I^2)) inside [0, 1].
    const double alpha = 2.0 / 3.0;
    SECTION("a noisy merge is traced, a noisy path merged") {
        CHECK(PhaseMix::fromMoments(above(100, 1, 2), alpha).shares(0).above == 0);
        CHECK(PhaseMix::fromMoments(above(0.01, 1, 100), alpha).shares(0).above == 1);
    }
    SECTION("in between, the closed form, on the grid of 0.05") {
        const PhaseMixMoments m = above(5, 1, 4);  // (4 - 2) / (2 (5 - 1)) = 0.25
        CHECK(PhaseMix::fromMoments(m, alpha).shares(0).above == Approx(0.25).margin(1e-6));
        // At iteration i the merge's variance is V / radiusSquaredFactor(i): 10 V at
        // i = 1000 (a factor 1000^-1/3), where the best share is 2 / 98, nearest 0.
        CHECK(PhaseMix::fromMoments(m, alpha).shares(999).above == 0);
    }
    SECTION("the part below the clip stays merged, whatever its moments") {
        PhaseMixMoments m = above(100, 1, 2);
        m.mergeCovariance[0][0] = 100;
        m.product[0][0] = 1;
        m.tracedSquare[0] = 2;
        CHECK(PhaseMix::fromMoments(m, alpha).shares(0).below == 1);
    }
    SECTION("no photon in a medium, or fixed shares") {
        const MergeShares none = PhaseMix::fromMoments({}, alpha).shares(5);
        CHECK((none.below == 1 && none.above == 1));
        CHECK(PhaseMix::fixed({1, 0.3f}).shares(5).above == 0.3f);
    }
}

TEST_CASE("phase mix: the pilot traces where paths find light, and merges under a small light", "[media][phase_mix]") {
    // In a closed room whose walls emit, a path finds light at its next vertex;
    // in the fog box lit by its small ceiling light, forward rays bring it.
    auto shares = [](const std::string& path, std::vector<std::pair<std::string, std::string>> edits) {
        auto scene = test::loadProjectScene(path, 64, edits);
        const RenderSettings s = RenderSettings::ofScene(*scene);
        const PhaseMix mix = PhaseMix::ofRender(*scene, s, s.spbpm);
        REQUIRE(mix.moments());
        INFO(path << ": " << mix.moments()->photons << " volume photons");
        CHECK(mix.moments()->photons > 1000);
        return mix.shares(0);
    };
    const std::vector<std::pair<std::string, std::string>> size64{{"width: 32", "width: 64"}, {"height: 32", "height: 64"}};
    const MergeShares slab = shares("tests/scenes/rooms/fog-touching.yaml", size64);  // g 0.9, the camera outside
    const MergeShares inside = shares("tests/scenes/rooms/fog-inside.yaml", size64);  // g -0.9
    const MergeShares fogBox = shares("scenes/fog-box/scene.yaml", {{"g: 0.3", "g: 0.8"}});
    INFO("merged below / above the clip: slab " << slab.below << " / " << slab.above << ", fog inside " << inside.below
                                                 << " / " << inside.above << ", fog box " << fogBox.below << " / " << fogBox.above);
    CHECK(slab.above < 0.2f);
    CHECK(inside.above < 0.2f);
    CHECK(fogBox.above > 0.8f);
    CHECK((slab.below == 1 && inside.below == 1 && fogBox.below == 1));  // the part below the clip stays merged
}

TEST_CASE("phase mix: phase_clip and phase_clip_merge are read and checked", "[media][phase_mix][scene]") {
    auto settings = [](const std::string& render) {
        return RenderSettings::ofScene(*Scene::fromText(
            "camera: {look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}\nrender: " + render + "\nshapes:\n  - {type: rectangle}\n",
            "/tmp/spbpm-tests/phase-clip.yaml"));
    };
    CHECK(settings("{}").spbpm.phaseClip == 4);
    CHECK_FALSE(settings("{}").spbpm.phaseClipMerge);
    CHECK_FALSE(settings("{phase_clip_merge: auto}").spbpm.phaseClipMerge);
    CHECK(settings("{phase_clip_merge: 0.25}").spbpm.phaseClipMerge == 0.25);
    CHECK(settings("{phase_clip: 0}").spbpm.phaseMax() == INFINITY);
    CHECK_THROWS_WITH(settings("{phase_clip: 0.05}"), Catch::Contains("phase-clip.yaml:2") && Catch::Contains("phase_clip"));
    CHECK_THROWS_WITH(settings("{phase_clip_merge: 2}"), Catch::Contains("phase_clip_merge"));
    CHECK_THROWS_WITH(settings("{phase_clip_merge: sometimes}"), Catch::Contains("phase_clip_merge"));
}
