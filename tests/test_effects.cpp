// Light components ("effects"): what a scene can produce, each component of SPBPM
// against the same component of the path tracer, a render restricted to one
// component against that layer of the full render, the EXR's layers summing
// to its image, and no work for the effects a scene cannot produce.
#include <catch2/catch.hpp>
#include "integrators/render_loop.h"
#include "output/exr.h"
#include "output/render_outputs.h"
#include "render_check.h"
#include "scene/effect_analysis.h"
#include "temp_dir.h"

using namespace spbpm;

namespace {

constexpr const char* kCaustics = "scenes/cornell-caustics/scene.yaml";

RenderSettings withEffects(RenderSettings s, const std::string& integrator, const std::string& effects) {
    s.integrator = *kIntegratorNames.find(integrator);
    s.effects = Effects::parse(effects);
    s.spbpm.method = ParallelMethod::Sync;
    return s;
}

/// A light path counted in the wrong layer moves much of a layer's light: a 4 %
/// bias over a layer fails (12 % in a block). The caustic layer, a few bright
/// pixels that the path tracer finds only by chance, is the noisiest: there
/// 20 % (40 % in a block).
test::Power layerPower(LightComponent c) {
    return c == LightComponent::Caustics ? test::Power{0.05, 0.1} : test::Power{0.01, 0.03};
}

/// The direct, indirect and caustic layers of SPBPM (at a full render's radius
/// on a 32 x 32 film) against the path tracer's, each to 2 % (8 % in a block),
/// the caustics to the power given.
void checkLayersAgree(const Scene& scene, test::Power caustics) {
    RenderSettings pt = withEffects(RenderSettings::ofScene(scene), "pt", "direct,indirect,caustics,volume");
    RenderSettings photon = withEffects(RenderSettings::ofScene(scene), "spbpm", "direct,indirect,caustics,volume");
    photon.spbpm.initialRadiusPixels *= 32.0 / 256.0;
    for (LightComponent c : {LightComponent::Direct, LightComponent::Indirect, LightComponent::Caustics}) {
        INFO("component " << toString(c));
        const test::Power power = c == LightComponent::Caustics ? caustics : test::Power{0.02, 0.08};
        test::checkEstimatesAgree(test::renderBlocks(scene, pt, 4000, 16, {}, c),
                                  test::renderBlocks(scene, photon, 1200, 16, {}, c), "pt", "spbpm", power);
    }
}

}  // namespace

TEST_CASE("effects: what each scene can produce, and why", "[effects]") {
    auto box = test::loadProjectScene("scenes/cornell-box/scene.yaml", 16);
    const EffectAnalysis a = analyzeEffects(*box);
    CHECK(a.possible.names() == "direct, indirect");
    CHECK(a.reason[size_t(LightComponent::Caustics)] == "no specular surface");
    CHECK(a.reason[size_t(LightComponent::Volume)] == "no medium");
    CHECK(analyzeEffects(*test::loadProjectScene(kCaustics, 16)).possible.names() == "direct, indirect, caustics");
    CHECK(analyzeEffects(*test::loadProjectScene("scenes/fog-box/scene.yaml", 16)).possible.names() ==
          "direct, indirect, volume");
    CHECK(a.active(Effects::parse("caustics,indirect")).names() == "indirect");
    CHECK_THROWS_WITH(Effects::parse("direct,caustic"), Catch::Contains("got 'caustic'"));
    CHECK_THROWS_WITH(RenderSettings::ofScene(*test::loadProjectScene("scenes/cornell-box/scene.yaml", 16,
                                                                      {{"render:\\n", "render:\n  effects: [glow]\n"}})),
                      Catch::Contains("render.effects[0]: must be direct, indirect, caustics or volume, got 'glow'"));
}

TEST_CASE("effects: each component of SPBPM agrees with the path tracer's", "[effects][slow]") {
    auto scene = test::loadProjectScene(kCaustics, 32);
    RenderSettings pt = withEffects(RenderSettings::ofScene(*scene), "pt", "direct,indirect,caustics,volume");
    RenderSettings photon = withEffects(RenderSettings::ofScene(*scene), "spbpm", "direct,indirect,caustics,volume");
    photon.spbpm.initialRadiusPixels *= 32.0 / 256.0;  // the world radius of a full-size render
    for (LightComponent c : {LightComponent::Direct, LightComponent::Indirect, LightComponent::Caustics}) {
        INFO("component " << toString(c));
        test::checkEstimatesAgree(test::renderBlocks(*scene, pt, 1500, 16, {}, c),
                                  test::renderBlocks(*scene, photon, 400, 16, {}, c), "pt", "spbpm", layerPower(c));
    }
}

TEST_CASE("effects: rough surfaces scatter, near-specular ones focus caustics, and each layer agrees with the path tracer's",
          "[effects][glossy]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32, test::kGlossyCornellBox);
    const EffectAnalysis a = analyzeEffects(*scene);
    CHECK(a.possible.names() == "direct, indirect, caustics");
    CHECK(a.reason[size_t(LightComponent::Caustics)] == "1 specular surface");  // the near-specular back wall
    CHECK(a.reason[size_t(LightComponent::Indirect)] == "7 non-specular surfaces");
    // Glossy photons in kernels of a full render's size on a 32 x 32 film are
    // noisy: each layer is held to 2 % (8 % in a block), the caustics of the
    // copper wall to 6 % (20 %); a path moved to the wrong layer moves far more.
    checkLayersAgree(*scene, {0.06, 0.2});
}

TEST_CASE("effects: a render of one component is that layer of the full render", "[effects][slow]") {
    auto scene = test::loadProjectScene(kCaustics, 32);
    for (const char* integrator : {"spbpm", "pt"}) {
        INFO(integrator);
        const RenderSettings all = withEffects(RenderSettings::ofScene(*scene), integrator, "direct,indirect,caustics,volume");
        for (LightComponent c : {LightComponent::Direct, LightComponent::Indirect, LightComponent::Caustics}) {
            INFO("component " << toString(c));
            const RenderSettings alone = withEffects(RenderSettings::ofScene(*scene), integrator, std::string(toString(c)));
            // The two share their seeds (direct light is the same paths, bit for
            // bit), so the difference's true standard error is below this bound,
            // which takes them as independent: a 10 % change of a layer fails;
            // of the caustic layer, noise to 12 % in the path tracer's 300
            // iterations, only a gross one.
            const test::Power power = c == LightComponent::Caustics ? test::Power{0.15, 0.25} : test::Power{0.025, 0.06};
            test::checkEstimatesAgree(test::renderBlocks(*scene, all, 300, 16, {}, c),
                                      test::renderBlocks(*scene, alone, 300, 16), "layer", "alone", power);
        }
    }
}

TEST_CASE("effects: the EXR's layers sum to its image, and what a scene cannot produce costs nothing", "[effects]") {
    auto scene = test::loadProjectScene(kCaustics, 24);
    RenderSettings s = RenderSettings::ofScene(*scene);
    s.iterations = 20;
    FilmAccumulator film = makeFilm(*scene, s);
    const RenderStats stats = renderProgressively(*scene, s, film);
    CHECK(stats.effects.active.names() == "direct, indirect, caustics");
    CHECK(stats.counts.causticDeposits > 0);
    CHECK(stats.counts.beamQueries == 0);
    CHECK(stats.counts.volumeDeposits == 0);
    CHECK(stats.counts.deposits > 0);
    // As a user reads them: the file's beauty against the sum of its layers
    // (written apart, from the film's components), and no layer for volume light.
    test::TempDir dir;
    const std::string path = dir.file("out.exr");
    Provenance provenance;
    provenance.scene = "scene.yaml";
    writeRenderOutputs(path, film, stats, provenance, OutputSet{true, false});
    const FloatImage image = readExr(path);
    FloatImage sum(image.width, image.height);
    for (const char* layer : {"direct", "indirect", "caustics"}) {
        const FloatImage part = readExr(path, layer);
        for (size_t i = 0; i < sum.pixels.size(); ++i) sum.pixels[i] += part.pixels[i];
    }
    CHECK_THROWS_WITH(readExr(path, "volume"), Catch::Contains("no channel volume.R"));
    double beauty = 0;
    for (size_t i = 0; i < sum.pixels.size(); ++i) {
        CHECK(sum.pixels[i].r == Approx(image.pixels[i].r).epsilon(1e-5).margin(1e-7));
        CHECK(sum.pixels[i].b == Approx(image.pixels[i].b).epsilon(1e-5).margin(1e-7));
        beauty += luminance(image.pixels[i]);
    }
    CHECK(beauty > 0);

    s.effects = Effects::parse("direct");  // no forward ray can add to it
    FilmAccumulator direct = makeFilm(*scene, s);
    const RenderStats d = renderProgressively(*scene, s, direct);
    CHECK(d.counts.forwardRays == 0);
    CHECK(d.counts.deposits == 0);
    CHECK(luminance(direct.componentImage(LightComponent::Indirect).pixels[300]) == 0);
}

TEST_CASE("effects: a smooth plastic's base scatters, its mirror and a mask's holes pass light on as caustics, and each "
          "layer agrees with the path tracer's", "[effects][mixed]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32, test::kLayeredCornellBox);
    const EffectAnalysis a = analyzeEffects(*scene);
    CHECK(a.possible.names() == "direct, indirect, caustics");
    // the plastic floor and small box, the lattice and the veiled back wall
    CHECK(a.reason[size_t(LightComponent::Caustics)] == "4 specular surfaces");
    CHECK(a.reason[size_t(LightComponent::Indirect)] == "8 non-specular surfaces");
    // A path whose lobe the two estimators counted apart would move light between
    // layers. Each layer is held to 2 % (8 % in a block), the caustics (the
    // mirrors' and the holes', 1.5 % of the image) to 6 % (25 %).
    checkLayersAgree(*scene, {0.06, 0.25});
}
