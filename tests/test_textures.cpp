// Tests of renderer/textures and of the texture coordinates of every shape:
// bitmap and checkerboard look up what Mitsuba 3 looks up, each shape's uv is
// Mitsuba's (both against tests/references/mitsuba/texture-probe.json, written
// by bench/references/probe_textures.py), the materials see their textures at
// the hit, and bad images and keys are errors naming file, line and key.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/scene_node.h"
#include "lights/environment_map.h"
#include "materials/diffuse.h"
#include "materials/rough_conductor.h"
#include "materials/rough_plastic.h"
#include "scene/scene.h"
#include "temp_dir.h"
#include "textures/texture.h"

using namespace spbpm;
using Catch::Matchers::Contains;

namespace {

const std::string kSource = SPBPM_SOURCE_DIR;
const std::string kTextureScene = kSource + "/tests/scenes/textures/probe.yaml";  // names files beside it

const nlohmann::json& probe() {
    static const nlohmann::json record = nlohmann::json::parse(test::readText(kSource + "/tests/references/mitsuba/texture-probe.json"));
    return record;
}

/// A probe's texture, written with spbpm's keys, as a YAML flow value.
std::string yamlOf(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
    if (v.is_number()) return v.dump();
    std::ostringstream s;
    if (v.is_array()) {
        s << "[";
        for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << yamlOf(v[i]);
        s << "]";
        return s.str();
    }
    s << "{";
    bool first = true;
    for (const auto& [key, value] : v.items()) {
        s << (first ? "" : ", ") << key << ": ";
        first = false;
        if (key == "to_uv" || key == "transform") {  // a row-major 4 x 4 matrix
            s << "[{matrix: [";
            for (size_t i = 0; i < 16; ++i) s << (i ? ", " : "") << value[i / 4][i % 4].dump();
            s << "]}]";
        } else {
            s << yamlOf(value);
        }
    }
    s << "}";
    return s.str();
}

RgbTexture textureOf(const std::string& yaml, ValueRange range = {0, 1}) {
    const SceneNode root = SceneNode::parse("texture: " + yaml + "\n", kTextureScene);
    return readRgbTexture(root.optionalChild("texture"), Rgb(0), range);
}

SurfaceHit hitAt(Vec2 uv) {
    SurfaceHit h;
    h.ng = h.ns = {0, 0, 1};
    h.uv = uv;
    return h;
}

std::string loadError(const std::string& materials, const std::string& file = kTextureScene) {
    try {
        Scene::fromText("camera: {fov: 40, look_at: {origin: [0, 0, 5], target: [0, 0, 0]}}\n"
                        "film: {width: 8, height: 8}\nmaterials:\n" + materials +
                            "shapes: [{type: rectangle, material: m}]\n",
                        file);
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no error");
    return "";
}

}  // namespace

TEST_CASE("textures: bitmap and checkerboard look up what Mitsuba 3 looks up", "[textures]") {
    // Every filter and wrap mode, 8-bit sRGB, raw, one channel, float EXR, to_uv:
    // 48 random uv each, spread over [-1.5, 2.5]^2 so that every wrap is crossed.
    // Mitsuba computes in float as spbpm does; 1e-5 sees any texel or weight wrong.
    double worst = 0;
    size_t lookups = 0;
    for (const auto& entry : probe().at("lookups")) {
        const std::string yaml = yamlOf(entry.at("texture"));
        INFO(yaml);
        const RgbTexture texture = textureOf(yaml);
        for (const auto& row : entry.at("lookups")) {
            const Vec2 uv{row[0].get<float>(), row[1].get<float>()};
            const Rgb ours = texture.eval(hitAt(uv)), theirs(row[2].get<float>(), row[3].get<float>(), row[4].get<float>());
            INFO("uv (" << uv.x << ", " << uv.y << "): spbpm " << ours.r << " " << ours.g << " " << ours.b << ", Mitsuba "
                        << theirs.r << " " << theirs.g << " " << theirs.b);
            for (int k = 0; k < 3; ++k) {
                const double error = std::abs(double(ours[k]) - theirs[k]);
                worst = std::max(worst, error);
                CHECK(error <= 1e-5 + 1e-5 * theirs[k]);
            }
            ++lookups;
        }
    }
    CHECK(lookups >= 400);
    WARN("texture lookups against Mitsuba: " << lookups << ", largest difference " << worst);
}

TEST_CASE("environment maps: Mitsuba's envmap seen along every direction", "[textures][lights]") {
    // sky.exr as it is, and scaled and turned by a rotation; 64 random directions
    // each, on the sun, the sky, the ground and round the seam alike.
    double worst = 0;
    for (const auto& entry : probe().at("environments")) {
        const std::string yaml = yamlOf(entry.at("envmap"));  // its keys, as create() reads them
        INFO(yaml);
        const SceneNode root = SceneNode::parse("light: " + yaml + "\n", kTextureScene);
        const auto env = EnvironmentMap::create(root.child("light"));
        const auto& map = dynamic_cast<const EnvironmentMap&>(*env);
        for (const auto& row : entry.at("lookups")) {
            const Vec3 w{row[0].get<float>(), row[1].get<float>(), row[2].get<float>()};
            const Rgb ours = map.Le(w), theirs(row[3].get<float>(), row[4].get<float>(), row[5].get<float>());
            INFO("along (" << w.x << ", " << w.y << ", " << w.z << "): spbpm " << ours.g << ", Mitsuba " << theirs.g);
            for (int k = 0; k < 3; ++k) {
                const double error = std::abs(double(ours[k]) - theirs[k]) / std::max(1.0f, theirs[k]);
                worst = std::max(worst, error);
                CHECK(error <= 1e-4);
            }
        }
    }
    WARN("environment map against Mitsuba: largest relative difference " << worst);
}

TEST_CASE("textures: every shape's texture coordinates, tangents and derivatives are Mitsuba's", "[textures]") {
    // uv-probe.xml: rectangle, cube, disk, sphere, cylinder, OBJ (flipped and not),
    // PLY, serialized, and an OBJ without uv (its barycentrics), each turned by its
    // to_world. The probe kept hits where uv is smooth, so the tessellated disk and
    // cylinder (whose surfaces lie within 1e-4 of Mitsuba's) meet the same uv.
    auto scene = Scene::load(kSource + "/tests/scenes/mitsuba/uv-probe.xml");
    size_t compared = 0;
    double worst = 0, worstTangent = 0, worstDerivative = 0;
    std::map<std::string, int> hitsOn;
    for (const auto& h : probe().at("hits")) {
        const Vec3 o{h["o"][0].get<float>(), h["o"][1].get<float>(), h["o"][2].get<float>()};
        const Vec3 d{h["d"][0].get<float>(), h["d"][1].get<float>(), h["d"][2].get<float>()};
        const Vec3 p{h["p"][0].get<float>(), h["p"][1].get<float>(), h["p"][2].get<float>()};
        const auto hit = scene->geometry->intersect(Ray{o, d});
        INFO("ray from (" << o.x << ", " << o.y << ", " << o.z << ") along (" << d.x << ", " << d.y << ", " << d.z << ")");
        REQUIRE(hit);
        CHECK(length(hit->p - p) < 2e-3f);
        const double du = std::abs(hit->uv.x - h["uv"][0].get<double>()), dv = std::abs(hit->uv.y - h["uv"][1].get<double>());
        INFO("on " << hit->shape->name << ": spbpm uv (" << hit->uv.x << ", " << hit->uv.y << "), Mitsuba (" << h["uv"][0] << ", " << h["uv"][1] << ")");
        CHECK(std::max(du, dv) < 1e-3);
        worst = std::max({worst, du, dv});
        // the shading frame's s, along u: where anisotropic roughness points
        const Vec3 s{h["s"][0].get<float>(), h["s"][1].get<float>(), h["s"][2].get<float>()}, ours = hit->tangentFrame(hit->ns).s;
        INFO("tangent: spbpm (" << ours.x << ", " << ours.y << ", " << ours.z << "), Mitsuba (" << s.x << ", " << s.y << ", " << s.z << ")");
        CHECK(dot(ours, s) > 1 - 1e-3f);
        worstTangent = std::max(worstTangent, 1 - double(dot(ours, s)));
        // dp/du and dp/dv themselves, whose lengths a bump map's slopes are measured against
        for (const auto& [key, derivative] : {std::pair{"dpdu", hit->dpdu}, std::pair{"dpdv", hit->dpdv}}) {
            const Vec3 m{h[key][0].get<float>(), h[key][1].get<float>(), h[key][2].get<float>()};
            INFO(key << ": spbpm (" << derivative.x << ", " << derivative.y << ", " << derivative.z << "), Mitsuba (" << m.x << ", "
                     << m.y << ", " << m.z << ")");
            const double error = length(derivative - m) / std::max(length(m), 1e-6f);
            CHECK(error < 2e-3);
            worstDerivative = std::max(worstDerivative, error);
        }
        ++compared;
        ++hitsOn[hit->shape->name];
    }
    CHECK(compared >= 600);
    CHECK(hitsOn.size() == scene->shapes.size());  // every shape probed, 25 times at least
    for (const auto& [name, count] : hitsOn) {
        INFO(name);
        CHECK(count >= 25);
    }
    WARN("texture coordinates against Mitsuba: " << compared << " hits, largest difference " << worst
                                                   << "; tangents: largest 1 - cos " << worstTangent
                                                   << "; dp/du, dp/dv: largest relative error " << worstDerivative);
}

TEST_CASE("textures: materials see their textures at the hit, in eval and in sample alike", "[textures]") {
    // A checkerboard of 0.8 and 0.2: f at a hit in a 0.8 square is four times f in a
    // 0.2 square, and every sample's weight is f |cos| / pdf at its own hit.
    const RgbTexture checks = textureOf("{type: checkerboard, color0: 0.8, color1: 0.2}");
    const SurfaceHit bright = hitAt({0.2f, 0.3f}), dark = hitAt({0.7f, 0.3f});
    const Diffuse diffuse(checks);
    const RoughPlastic plastic(MicrofacetDistribution(MicrofacetDistribution::Type::GGX, 0.3f), {1.5f, checks, Rgb(1), false});
    const RoughConductor metal(MicrofacetDistribution(MicrofacetDistribution::Type::Beckmann, 0.4f), ConductorReflectance{checks, false, Rgb(0), Rgb(0)});
    const Vec3 wo = normalize(Vec3(0.3f, -0.2f, 0.9f)), wi = normalize(Vec3(-0.4f, 0.1f, 0.8f));
    CHECK(diffuse.eval(bright, wo, wi).g == Approx(4 * diffuse.eval(dark, wo, wi).g));
    CHECK(metal.eval(bright, wo, wi).g == Approx(4 * metal.eval(dark, wo, wi).g));
    // the plastic's base darkens with the texture, its coat does not
    const float plasticBright = plastic.eval(bright, wo, wi).g, plasticDark = plastic.eval(dark, wo, wi).g;
    CHECK(plasticBright > plasticDark);
    CHECK(plasticBright < 4 * plasticDark);
    // a roughness texture: at each hit, the material of the roughness there
    const RgbTexture roughness = textureOf("{type: checkerboard, color0: 0.6, color1: 0.2}");
    const auto ggx = MicrofacetDistribution::Type::GGX;
    const ConductorReflectance silver{Rgb(0.9f), false, Rgb(0), Rgb(0)};
    const RoughConductor texturedMetal(Roughness(ggx, roughness, roughness), silver);
    CHECK(texturedMetal.eval(bright, wo, wi).g == Approx(RoughConductor(MicrofacetDistribution(ggx, 0.6f), silver).eval(bright, wo, wi).g));
    CHECK(texturedMetal.eval(dark, wo, wi).g == Approx(RoughConductor(MicrofacetDistribution(ggx, 0.2f), silver).eval(dark, wo, wi).g));
    CHECK_FALSE(texturedMetal.keepsPhoton());  // smooth in places: it passes the path on everywhere
    const RgbTexture rougher = textureOf("{type: checkerboard, color0: 0.6, color1: 0.35}", {0, 4});
    CHECK(RoughConductor(Roughness(ggx, rougher, rougher), silver).keepsPhoton());
    for (const Material* m : std::initializer_list<const Material*>{&diffuse, &plastic, &metal, &texturedMetal})
        for (const SurfaceHit& at : {bright, dark})
            for (float u : {0.1f, 0.35f, 0.6f, 0.85f}) {
                auto s = m->sample(at, wo, u, {u, 1 - u}, Transport::Radiance);
                if (!s) continue;
                const Rgb expect = m->eval(at, wo, s->wi) * (std::abs(s->wi.z) / s->pdf);
                CHECK(s->weight.g == Approx(expect.g).epsilon(1e-3));
            }
}

TEST_CASE("textures: bad images and keys are errors naming file, line and key", "[textures]") {
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: bitmap, filename: missing.png}}\n"),
               Contains("probe.yaml:4:") && Contains("materials.m.reflectance.filename") && Contains("missing.png") &&
                   Contains("no such file"));
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: bitmap, filename: bright.exr}}\n"),
               Contains("materials.m.reflectance.filename") && Contains("texel (0, 1)") && Contains("[0, 1]"));
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: bitmap, filename: grid.png, filter_type: cubic}}\n"),
               Contains("materials.m.reflectance.filter_type") && Contains("bilinear or nearest"));
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: noise}}\n"),
               Contains("materials.m.reflectance.type") && Contains("unknown texture type 'noise'"));
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: checkerboard, color0: 1.5}}\n"),
               Contains("materials.m.reflectance.color0") && Contains("[0, 1]"));
    CHECK_THAT(loadError("  m: {type: diffuse, reflectance: {type: checkerboard, colour0: 0.5}}\n"),
               Contains("materials.m.reflectance.colour0") && Contains("unknown key"));
    // damaged images: no image at all, and a PNG cut short
    test::TempDir dir;
    const std::string scene = (dir.path / "scene.yaml").string();
    test::writeText((dir.path / "noise.png").string(), std::string("\x89PNG\r\n\x1a\n", 8) + std::string(200, 'x'));
    const std::string png = test::readText(kSource + "/tests/scenes/textures/grid.png");
    test::writeText((dir.path / "short.png").string(), png.substr(0, png.size() / 2));
    test::writeText((dir.path / "empty.exr").string(), "");
    for (const char* file : {"noise.png", "short.png", "empty.exr"}) {
        INFO(file);
        CHECK_THAT(loadError(std::string("  m: {type: diffuse, reflectance: {type: bitmap, filename: ") + file + "}}\n", scene),
                   Contains("scene.yaml:4:") && Contains("materials.m.reflectance.filename") && Contains(std::string("cannot read '") ));
    }
}

TEST_CASE("textures: a bitmap's luminance slopes are Mitsuba's eval_1_grad, through to_uv", "[textures]") {
    // Mitsuba 3.9.1 at uv (0.37, 0.61). Its luminance weighs (0.212671, 0.715160,
    // 0.072169), spbpm's the accuracy metric's (0.2126, 0.7152, 0.0722): 3e-4 apart
    // on the colourful grid's slopes, where texels' differences cancel.
    const SurfaceHit hit = hitAt({0.37f, 0.61f});
    const Vec2 grid = textureOf("{type: bitmap, filename: grid.png, raw: true, to_uv: [{scale: [2, 3, 1]}]}").luminanceGradient(hit);
    CHECK(grid.x == Approx(-12.9474).epsilon(5e-4));
    CHECK(grid.y == Approx(1.40998).epsilon(5e-4));
    const Vec2 grey = textureOf("{type: bitmap, filename: grey.png}").luminanceGradient(hit);
    CHECK(grey.x == Approx(0.462924).epsilon(1e-4));
    CHECK(grey.y == Approx(1.25691).epsilon(1e-4));
    const Vec2 nearest = textureOf("{type: bitmap, filename: grey.png, filter_type: nearest}").luminanceGradient(hit);
    CHECK((nearest.x == 0 && nearest.y == 0));
    // and they are the slopes of the lookup itself, by central differences inside a texel
    const RgbTexture heights = textureOf("{type: bitmap, filename: linear.exr, to_uv: [{rotate: {axis: [0, 0, 1], angle: 20}}]}");
    const float h = 1e-3f;
    const Vec2 slope = heights.luminanceGradient(hitAt({0.3f, 0.4f}));
    const double du = (luminance(heights.eval(hitAt({0.3f + h, 0.4f}))) - luminance(heights.eval(hitAt({0.3f - h, 0.4f})))) / (2 * h);
    const double dv = (luminance(heights.eval(hitAt({0.3f, 0.4f + h}))) - luminance(heights.eval(hitAt({0.3f, 0.4f - h})))) / (2 * h);
    CHECK(slope.x == Approx(du).epsilon(2e-3));
    CHECK(slope.y == Approx(dv).epsilon(2e-3));
}

TEST_CASE("normal and bump maps: bad keys are errors naming file, line and key", "[textures]") {
    CHECK_THAT(loadError("  m: {type: normalmap, normalmap: 0.5, bsdf: {type: mask, bsdf: {type: diffuse}}}\n"),
               Contains("probe.yaml:4:") && Contains("materials.m.bsdf.type") && Contains("one part only"));
    CHECK_THAT(loadError("  m: {type: normalmap, bsdf: {type: diffuse}}\n"), Contains("materials.m") && Contains("normalmap"));
    CHECK_THAT(loadError("  m: {type: blendbsdf, bsdfs: [{type: diffuse}, {type: normalmap, normalmap: 0.5, bsdf: {type: diffuse}}]}\n"),
               Contains("materials.m.bsdfs[1].type") && Contains("not 'normalmap'"));
    CHECK_THAT(loadError("  m: {type: normalmap, normalmap: [0.5, 0.5, 1.5], bsdf: {type: diffuse}}\n"),
               Contains("materials.m.normalmap") && Contains("[0, 1]"));
    CHECK_THAT(loadError("  m: {type: normalmap, normalmap: {type: bitmap, filename: bright.exr}, bsdf: {type: diffuse}}\n"),
               Contains("materials.m.normalmap.filename") && Contains("[0, 1]"));
    CHECK_THAT(loadError("  m: {type: normalmap, normalmap: 0.5, bsdf: {type: diffuse}, flip: true}\n"),
               Contains("materials.m.flip") && Contains("unknown key"));
    CHECK_THAT(loadError("  m: {type: normalmap, normalmap: 0.5, mirrored_back: true, bsdf: {type: dielectric}}\n"),
               Contains("materials.m.bsdf.type") && Contains("reflects only"));
    CHECK_THAT(loadError("  m: {type: bumpmap, height: {type: checkerboard}, bsdf: {type: diffuse}}\n"),
               Contains("materials.m.height.type") && Contains("no slopes"));
    CHECK_THAT(loadError("  m: {type: bumpmap, height: {type: bitmap, filename: grey.png}, bsdf: {type: bumpmap, "
                         "height: {type: bitmap, filename: grey.png}, bsdf: {type: diffuse}}}\n"),
               Contains("materials.m.bsdf.type") && Contains("another normalmap or bumpmap"));
}

TEST_CASE("textures: Mitsuba's <texture> elements, nested and referenced, become spbpm's", "[textures][mitsuba]") {
    const std::string xml =
        "<scene version=\"3.0.0\">\n"
        "  <sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>\n"
        "    <film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film></sensor>\n"
        "  <texture type=\"checkerboard\" id=\"checks\"><rgb name=\"color0\" value=\"0.8, 0.7, 0.6\"/></texture>\n"
        "  <shape type=\"rectangle\"><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"checks\"/></bsdf></shape>\n"
        "  <shape type=\"rectangle\"><bsdf type=\"roughplastic\">\n"
        "    <texture type=\"bitmap\" name=\"diffuse_reflectance\"><string name=\"filename\" value=\"grid.png\"/>\n"
        "      <string name=\"filter_type\" value=\"nearest\"/><boolean name=\"accel\" value=\"false\"/>\n"
        "      <transform name=\"to_uv\"><scale x=\"2\" y=\"3\"/></transform></texture></bsdf></shape>\n"
        "  SECOND\n"
        "</scene>\n";
    auto scene = Scene::fromText(std::regex_replace(xml, std::regex("SECOND"), ""), kSource + "/tests/scenes/textures/probe.xml");
    CHECK(scene->shapes.size() == 2);
    auto errorOf = [&](const std::string& second) {
        try {
            Scene::fromText(std::regex_replace(xml, std::regex("SECOND"), second), kSource + "/tests/scenes/textures/probe.xml");
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(errorOf("<shape type=\"rectangle\"><bsdf type=\"diffuse\"><texture type=\"mesh_attribute\" name=\"reflectance\"/></bsdf></shape>"),
               Contains("probe.xml:10:") && Contains("spbpm does not render the texture 'mesh_attribute'"));
    CHECK_THAT(errorOf("<shape type=\"rectangle\"><bsdf type=\"diffuse\"><float name=\"reflectance\" value=\"0.5\"/>"
                       "<ref name=\"reflectance\" id=\"checks\"/></bsdf></shape>"),
               Contains("probe.xml:10:") && Contains("'reflectance' is given twice"));
    CHECK_THAT(errorOf("<shape type=\"rectangle\"><bsdf type=\"diffuse\"><texture type=\"bitmap\" name=\"reflectance\">"
                       "<string name=\"filename\" value=\"grid.png\"/><float name=\"gamma\" value=\"2\"/></texture></bsdf></shape>"),
               Contains("probe.xml:10:") && Contains("gamma") && Contains("does not support this parameter"));
    // a blend of two BSDFs with densities, one of which refracts, is refused by name; of a smooth
    // one and any other, or of two reflecting ones, read with its weight texture
    CHECK_THAT(errorOf("<shape type=\"rectangle\"><bsdf type=\"blendbsdf\"><bsdf type=\"roughdielectric\"/><bsdf type=\"diffuse\"/></bsdf></shape>"),
               Contains("probe.xml:10:") && Contains("only if both reflect") && Contains("not 'roughdielectric'"));
    CHECK(errorOf("<shape type=\"rectangle\"><bsdf type=\"blendbsdf\"><bsdf type=\"dielectric\"/><bsdf type=\"roughdielectric\"/></bsdf></shape>") ==
          "no error");
    CHECK_THAT(errorOf("<shape type=\"rectangle\"><bsdf type=\"blendbsdf\"><bsdf type=\"diffuse\"/></bsdf></shape>"),
               Contains("blends two BSDFs"));
    CHECK(errorOf("<shape type=\"rectangle\"><bsdf type=\"blendbsdf\"><ref name=\"weight\" id=\"checks\"/>"
                  "<bsdf type=\"diffuse\"/><bsdf type=\"roughplastic\"/></bsdf></shape>") == "no error");
}
