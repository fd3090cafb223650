// Tests of renderer/scene/mitsuba: Mitsuba 3's XML scene language (defaults and
// defines, includes, ids and references, typed parameters, transforms), each
// plugin's translation with Mitsuba's names and defaults, the errors that name
// file, line and element, and the project's XML scenes against their YAML twins.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "film/accuracy.h"
#include "integrators/registry.h"
#include "integrators/render_settings.h"
#include "render_check.h"
#include "scene/scene.h"
#include "scene/scene_file.h"
#include "temp_dir.h"

using namespace spbpm;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kXmlPath = "/tmp/some/scene.xml";

/// A scene: a sensor with a box-filtered film, then `body`. The body starts on line 9.
std::string sceneXml(const std::string& body) {
    return "<scene version=\"3.0.0\">\n"
           "  <sensor type=\"perspective\">\n"
           "    <float name=\"fov\" value=\"40\"/>\n"
           "    <film type=\"hdrfilm\">\n"
           "      <integer name=\"width\" value=\"32\"/><integer name=\"height\" value=\"24\"/>\n"
           "      <rfilter type=\"box\"/>\n"
           "    </film>\n"
           "  </sensor>\n" +
           body + "\n</scene>\n";
}

SceneNode translated(const std::string& body, const SceneDefines& defines = {}) {
    return parseSceneText(sceneXml(body), kXmlPath, defines);
}

/// The message of the error that loading the whole text throws (fails if none does).
std::string errorOfText(const std::string& text, const SceneDefines& defines = {}) {
    try {
        RenderSettings::ofScene(*Scene::fromText(text, kXmlPath, defines));
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no error");
    return "";
}

std::string errorOf(const std::string& body) { return errorOfText(sceneXml(body)); }

const Vec3& vertex(const Scene& scene, size_t shape, size_t i) {
    return std::get<TriangleMesh>(scene.shapes.at(shape).geometry).positions.at(i);
}

}  // namespace

TEST_CASE("Mitsuba XML: <default>s fill $names, -D defines win, an undefined $name names itself", "[mitsuba]") {
    const std::string body = "<default name=\"r\" value=\"0.25\"/>\n"
                             "<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>";
    CHECK(translated(body).child("shapes").elements()[0].getNumber("radius") == 0.25);
    CHECK(translated(body, {{"r", "0.5"}}).child("shapes").elements()[0].getNumber("radius") == 0.5);
    CHECK_THAT(errorOf("<shape type=\"sphere\"><float name=\"radius\" value=\"$q\"/></shape>"),
               Contains("scene.xml:9:") && Contains("'$q' is not defined") && Contains("-D q=VALUE"));
    CHECK_THAT(errorOfText(sceneXml(""), {}), Contains("the scene has no <shape>") || Contains("at least one shape"));
}

TEST_CASE("Mitsuba XML: transforms compose as Mitsuba composes them, each operation after those above it", "[mitsuba]") {
    auto scene = Scene::fromText(sceneXml("<shape type=\"rectangle\"><transform name=\"to_world\">"
                                          "<scale value=\"2\"/><translate x=\"1\"/></transform></shape>\n"
                                          "<shape type=\"rectangle\"><transform name=\"to_world\">"
                                          "<translate x=\"1\"/><scale value=\"2\"/></transform></shape>\n"
                                          "<shape type=\"rectangle\"><transform name=\"to_world\">"
                                          "<rotate z=\"1\" angle=\"90\"/></transform></shape>\n"
                                          "<shape type=\"rectangle\"><transform name=\"to_world\">"
                                          "<matrix value=\"1 0 0 5  0 1 0 6  0 0 1 7  0 0 0 1\"/></transform></shape>"),
                                 kXmlPath);
    // the unit rectangle's corner (1, 1, 0), its vertex 2
    CHECK(vertex(*scene, 0, 2).x == Approx(3));  // scaled, then moved
    CHECK(vertex(*scene, 1, 2).x == Approx(4));  // moved, then scaled
    CHECK(vertex(*scene, 2, 1).y == Approx(1));  // (1, -1, 0) turned a quarter about z
    CHECK(vertex(*scene, 2, 1).x == Approx(1));
    CHECK(vertex(*scene, 3, 0).z == Approx(7));
}

TEST_CASE("Mitsuba XML: a <lookat> sensor sees what spbpm's look_at camera sees", "[mitsuba]") {
    auto xml = Scene::fromText(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"30\"/>"
        "<string name=\"fov_axis\" value=\"y\"/>"
        "<transform name=\"to_world\"><lookat origin=\"1, 2, 3\" target=\"0, 0.5, 0\" up=\"0, 1, 0\"/></transform>"
        "<film type=\"hdrfilm\"><integer name=\"width\" value=\"40\"/><integer name=\"height\" value=\"20\"/>"
        "<rfilter type=\"box\"/></film></sensor><shape type=\"sphere\"/></scene>",
        kXmlPath);
    auto yaml = Scene::fromText("camera: {fov: 30, fov_axis: y, look_at: {origin: [1, 2, 3], target: [0, 0.5, 0]}}\n"
                                "film: {width: 40, height: 20}\nshapes: [{type: sphere}]\n",
                                "/tmp/some/scene.yaml");
    for (auto [x, y] : {std::pair{0.5f, 0.5f}, {39.5f, 3.0f}, {20.0f, 10.0f}}) {
        Ray a = xml->camera.generateRay(x, y), b = yaml->camera.generateRay(x, y);
        CHECK(a.d.x == Approx(b.d.x).margin(1e-6));
        CHECK(a.d.y == Approx(b.d.y).margin(1e-6));
        CHECK(a.d.z == Approx(b.d.z).margin(1e-6));
        // Mitsuba's near clip (0.01 by default) starts the ray on the plane at that depth
        CHECK(dot(a.o - b.o, normalize(Vec3{0, 0.5, 0} - Vec3{1, 2, 3})) == Approx(0.01).epsilon(1e-3));
    }
}

TEST_CASE("Mitsuba XML: ids, forward and named references, includes and <path> folders", "[mitsuba]") {
    test::TempDir dir;
    fs::create_directories(dir.path / "parts");
    test::writeText((dir.path / "parts" / "materials.xml").string(),
                    "<scene version=\"3.0.0\">\n"
                    "  <default name=\"grey\" value=\"0.3\"/>\n"
                    "  <bsdf type=\"diffuse\" id=\"wall\"><rgb name=\"reflectance\" value=\"$grey\"/></bsdf>\n"
                    "</scene>\n");
    const std::string main = sceneXml("<include filename=\"parts/materials.xml\"/>\n"
                                      "<shape type=\"cube\"><ref id=\"wall\"/><ref name=\"interior\" id=\"fog\"/>"
                                      "<bsdf type=\"null\" id=\"later-unused\"/></shape>\n"
                                      "<shape type=\"sphere\"><ref id=\"glass\"/></shape>\n"
                                      "<bsdf type=\"dielectric\" id=\"glass\"/>\n"
                                      "<medium type=\"homogeneous\" id=\"fog\"/>");
    const std::string path = (dir.path / "scene.xml").string();
    test::writeText(path, main);
    SceneNode root = readSceneFile(path);
    auto shapes = root.child("shapes").elements();
    CHECK(root.child("materials").child(shapes[0].getString("material")).getRgb("reflectance").r == Approx(0.3f));
    CHECK(shapes[0].getString("interior") == "fog");
    CHECK(root.child("materials").child(shapes[1].getString("material")).getString("type") == "dielectric");

    CHECK_THAT(errorOf("<shape type=\"cube\"><ref id=\"nothing\"/></shape>"),
               Contains("scene.xml:9:") && Contains("no object has the id 'nothing'"));
    CHECK_THAT(errorOf("<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/>"),
               Contains("scene.xml:10:") && Contains("the id 'a' is already taken"));
    CHECK_THAT(errorOf("<include filename=\"missing.xml\"/>"), Contains("cannot open '/tmp/some/missing.xml' as a file"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><ref name=\"inside\" id=\"fog\"/></shape><medium type=\"homogeneous\" id=\"fog\"/>"),
               Contains("named 'interior' or 'exterior'"));
}

TEST_CASE("Mitsuba XML: each plugin takes Mitsuba's defaults, not spbpm's", "[mitsuba]") {
    SceneNode root = translated("<bsdf type=\"dielectric\" id=\"glass\"/>\n"
                                "<bsdf type=\"dielectric\" id=\"water\"><string name=\"int_ior\" value=\"Water\"/></bsdf>\n"
                                "<medium type=\"homogeneous\" id=\"fog\"><phase type=\"hg\"/></medium>\n"
                                "<shape type=\"cube\"><ref id=\"glass\"/><ref name=\"interior\" id=\"fog\"/></shape>\n"
                                "<shape type=\"cube\"><ref id=\"water\"/></shape>");
    SceneNode glass = root.child("materials").child("glass");
    CHECK(glass.getNumber("ior") == Approx(1.5046));   // bk7
    CHECK(glass.getNumber("ext_ior") == 1.000277);  // air
    CHECK(root.child("materials").child("water").getNumber("ior") == Approx(1.333));
    SceneNode fog = root.child("media").child("fog");
    CHECK(fog.getRgb("albedo").g == Approx(0.75f));
    CHECK(fog.child("phase").getNumber("g") == Approx(0.8));
    CHECK(root.child("render").getNumber("max_depth") == 65535);  // Mitsuba's -1: no limit
    SceneNode bare = translated("<shape type=\"cube\"/>");  // Mitsuba's default BSDF: one-sided diffuse 0.5
    SceneNode fallback = bare.child("materials").child(bare.child("shapes").elements()[0].getString("material"));
    CHECK(fallback.getNumber("reflectance") == 0.5);
    CHECK(fallback.getBool("one_sided", false));
    SceneNode light = translated("<shape type=\"cube\"><emitter type=\"area\"><rgb name=\"radiance\" value=\"1\"/></emitter></shape>");
    CHECK(light.child("materials").child(light.child("shapes").elements()[0].getString("material")).getNumber("reflectance") == 0);

    auto depthOf = [](const std::string& integrator) {
        return translated(integrator + "<shape type=\"cube\"/>").child("render").getNumber("max_depth");
    };
    CHECK(depthOf("<integrator type=\"volpath\"><integer name=\"max_depth\" value=\"12\"/>"
                  "<integer name=\"rr_depth\" value=\"3\"/></integrator>") == 12);
    CHECK(depthOf("<integrator type=\"path\"><integer name=\"max_depth\" value=\"-1\"/></integrator>") == 65535);
    CHECK(depthOf("<integrator type=\"direct\"/>") == 2);
    CHECK(depthOf("<integrator type=\"moment\"><integrator type=\"path\"><integer name=\"max_depth\" value=\"5\"/>"
                  "</integrator></integrator>") == 5);

    auto sampled = Scene::fromText(
        "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
        "<sampler type=\"stratified\"><integer name=\"sample_count\" value=\"16\"/><integer name=\"seed\" value=\"7\"/>"
        "<boolean name=\"jitter\" value=\"true\"/></sampler>"
        "<film type=\"hdrfilm\"/></sensor><shape type=\"cube\"/></scene>",
        kXmlPath);
    RenderSettings settings = RenderSettings::ofScene(*sampled);
    CHECK(settings.iterations.value_or(0) == 16);
    CHECK(settings.seed == 7);
    CHECK(settings.sampler == PathSampler::Stratified);  // Mitsuba's samplers but independent stratify
    CHECK_THROWS_WITH(Scene::fromText("<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/><sampler type=\"jittered\"/>"
                                      "<film type=\"hdrfilm\"/></sensor></scene>",
                                      kXmlPath),
                      Catch::Contains("scene.xml:1:") && Catch::Contains("jittered") && Catch::Contains("multijitter"));
    CHECK(sampled->film.width == 768);  // hdrfilm's own size and filter
    CHECK(sampled->film.height == 576);
    CHECK(sampled->film.filter.type() == PixelFilter::Type::Gaussian);
    CHECK(sampled->film.filter.radius() == 2);
    auto unfiltered = Scene::fromText("<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
                                      "<film type=\"hdrfilm\"><rfilter type=\"tent\"><float name=\"radius\" value=\"1.5\"/>"
                                      "</rfilter></film></sensor><shape type=\"cube\"/></scene>",
                                      kXmlPath);
    CHECK(unfiltered->film.filter.type() == PixelFilter::Type::Tent);
    CHECK(unfiltered->film.filter.radius() == 1.5);
}

TEST_CASE("Mitsuba XML: a pinhole's focus distance and shutter times, which change nothing, are read", "[mitsuba]") {
    // Mitsuba's own Cornell box (its documentation's cbox.xml) gives a perspective
    // sensor a focus_distance; Mitsuba 3.9.1's perspective takes it and the shutter times
    const std::string text = "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
                             "<float name=\"focus_distance\" value=\"1000\"/><float name=\"shutter_open\" value=\"0\"/>"
                             "<float name=\"shutter_close\" value=\"0.5\"/></sensor><shape type=\"cube\"/></scene>";
    CHECK_NOTHROW(RenderSettings::ofScene(*Scene::fromText(text, kXmlPath)));
}

TEST_CASE("Mitsuba XML: an area emitter declared on its own and referenced by its shape is that shape's light", "[mitsuba]") {
    // as in Mitsuba's own Cornell box: Mitsuba 3.9.1 loads one emitter, the shape's
    SceneNode root = translated("<emitter type=\"area\" id=\"lamp\"><rgb name=\"radiance\" value=\"1, 2, 3\"/></emitter>\n"
                                "<shape type=\"rectangle\"><ref id=\"lamp\"/></shape>");
    CHECK(root.child("lights").elements().empty());
    const Rgb emission = root.child("shapes").elements()[0].getRgb("emission");
    CHECK((emission.r == 1 && emission.g == 2 && emission.b == 3));
    CHECK_THAT(errorOf("<emitter type=\"area\"><rgb name=\"radiance\" value=\"1, 2, 3\"/></emitter><shape type=\"cube\"/>"),
               Contains("an area emitter goes inside the <shape> that emits"));
}

TEST_CASE("Mitsuba XML: a Mitsuba 0.x scene's names are upgraded as Mitsuba 3 upgrades them", "[mitsuba]") {
    SceneNode root = parseSceneText(
        "<scene version=\"0.6.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
        "<transform name=\"toWorld\"><lookAt origin=\"0, 0, 5\" target=\"0, 0, 0\" up=\"0, 1, 0\"/></transform>"
        "<sampler type=\"independent\"><integer name=\"sampleCount\" value=\"8\"/></sampler>"
        "<film type=\"hdrfilm\"><rfilter type=\"box\"/></film></sensor>"
        "<shape type=\"sphere\"><bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.33\"/></bsdf></shape></scene>",
        kXmlPath);
    CHECK(root.child("render").getNumber("iterations") == 8);
    CHECK(root.child("render").getString("sampler") == "independent");
    CHECK(root.child("camera").has("transform"));
    const std::string glass = root.child("shapes").elements()[0].getString("material");
    CHECK(root.child("materials").child(glass).getNumber("ior") == Approx(1.33));
}

TEST_CASE("Mitsuba XML: instances place each shape of their shapegroup after its own to_world", "[mitsuba]") {
    auto scene = Scene::fromText(sceneXml("<shape type=\"shapegroup\" id=\"g\">"
                                          "<shape type=\"rectangle\"><transform name=\"to_world\"><translate x=\"1\"/></transform></shape>"
                                          "<shape type=\"sphere\"><float name=\"radius\" value=\"0.5\"/></shape></shape>\n"
                                          "<shape type=\"instance\"><ref id=\"g\"/><transform name=\"to_world\"><scale value=\"2\"/>"
                                          "<translate y=\"3\"/></transform></shape>\n"
                                          "<shape type=\"instance\"><ref id=\"g\"/></shape>"),
                                 kXmlPath);
    REQUIRE(scene->shapes.size() == 4);  // the group itself renders nothing
    CHECK(vertex(*scene, 0, 2).x == Approx(4));  // (1, 1, 0) moved by 1, scaled by 2, raised by 3
    CHECK(vertex(*scene, 0, 2).y == Approx(5));
    CHECK(std::get<Sphere>(scene->shapes[1].geometry).radius == Approx(1));
    CHECK(std::get<Sphere>(scene->shapes[1].geometry).center.y == Approx(3));
    CHECK(vertex(*scene, 2, 2).x == Approx(2));
    CHECK_THAT(errorOf("<shape type=\"shapegroup\" id=\"g\"><shape type=\"cube\"><emitter type=\"area\">"
                       "<rgb name=\"radiance\" value=\"1\"/></emitter></shape></shape><shape type=\"instance\"><ref id=\"g\"/></shape>"),
               Contains("cannot emit"));
    CHECK_THAT(errorOf("<shape type=\"cube\" id=\"c\"/><shape type=\"instance\"><ref id=\"c\"/></shape>"),
               Contains("references one shapegroup"));
}

TEST_CASE("Mitsuba XML: a cylinder is Mitsuba's open tube, its fronts outward", "[mitsuba]") {
    auto scene = Scene::fromText(sceneXml("<shape type=\"cylinder\"><point name=\"p0\" x=\"1\" y=\"0\" z=\"0\"/>"
                                          "<point name=\"p1\" x=\"1\" y=\"2\" z=\"0\"/><float name=\"radius\" value=\"0.5\"/></shape>"),
                                 kXmlPath);
    Shape& tube = scene->shapes.at(0);
    CHECK(tube.area() == Approx(2 * M_PI * 0.5 * 2).epsilon(1e-5));
    const TriangleMesh& m = std::get<TriangleMesh>(tube.geometry);
    const Vec3 axisPoint(1, 0, 0);
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        Vec3 outward = (a + b + c) * (1.0f / 3) - axisPoint;
        outward.y = 0;
        REQUIRE(dot(cross(b - a, c - a), outward) > 0);
    }
    for (size_t v = 0; v < m.positions.size(); ++v) {
        Vec3 radial = m.positions[v] - Vec3(1, m.positions[v].y, 0);
        CHECK(dot(m.normals[v], radial) == Approx(0.5).epsilon(1e-5));  // unit and radial
    }
}

TEST_CASE("Mitsuba XML: spectra at wavelengths become the colours Mitsuba 3's RGB variants make of them", "[mitsuba]") {
    test::TempDir dir;
    test::writeText((dir.path / "k.spd").string(), "# the k of a metal\n400 3\n700 4  # nm, value\n");
    test::writeText((dir.path / "scene.xml").string(),
                    sceneXml("<shape type=\"cube\"><bsdf type=\"diffuse\">"
                             "<spectrum name=\"reflectance\" value=\"400:0.1, 500:0.5, 600:0.8, 700:0.9\"/></bsdf></shape>\n"
                             "<shape type=\"sphere\"><bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"400:1.5, 700:0.5\"/>"
                             "<spectrum name=\"k\" filename=\"k.spd\"/></bsdf></shape>\n"
                             "<emitter type=\"point\"><spectrum name=\"intensity\" value=\"400:1, 500:2, 600:3, 700:1\"/></emitter>"));
    SceneNode root = readSceneFile((dir.path / "scene.xml").string());
    auto shapes = root.child("shapes").elements();
    auto colourOf = [&](const SceneNode& node, const char* key) { return node.getRgb(key); };
    // Mitsuba 3.9.1's own values (mi.traverse of the same objects in scalar_rgb)
    auto near = [](Rgb a, Rgb b) { return std::abs(a.r - b.r) < 2e-4f * (1 + b.r) && std::abs(a.g - b.g) < 2e-4f * (1 + b.g) && std::abs(a.b - b.b) < 2e-4f * (1 + b.b); };
    CHECK(near(colourOf(root.child("materials").child(shapes[0].getString("material")), "reflectance"), Rgb(0.878015f, 0.635779f, 0.270342f)));
    SceneNode metal = root.child("materials").child(shapes[1].getString("material"));
    CHECK(near(colourOf(metal, "eta"), Rgb(0.688865f, 1.02318f, 1.35632f)));
    CHECK(near(colourOf(metal, "k"), Rgb(3.79017f, 3.47572f, 3.12077f)));
    CHECK(near(colourOf(root.child("lights").elements()[0], "intensity"), Rgb(3.2733f, 2.37093f, 1.25253f)));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"500:0.1, 400:0.5\"/></bsdf></shape>"),
               Contains("the wavelengths must increase"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"400:0.1, 500\"/></bsdf></shape>"),
               Contains("wavelength:value pairs"));
}

TEST_CASE("Mitsuba XML: blackbody light has the colour Mitsuba 3's spectral variant renders", "[mitsuba]") {
    // bench/references/probe_blackbody.py: Mitsuba's scalar_spectral render of each
    // blackbody filling a view, per channel with its standard error
    const nlohmann::json probe = nlohmann::json::parse(
        test::readText(std::string(SPBPM_SOURCE_DIR) + "/tests/references/mitsuba/blackbody-probe.json"));
    for (const auto& c : probe.at("cases")) {
        const std::string kelvin = c.at("spectrum").at("temperature").dump();
        INFO(kelvin << " K");
        const std::string spectrum = "<spectrum type=\"blackbody\" name=\"NAME\"><float name=\"temperature\" value=\"" + kelvin + "\"/></spectrum>";
        auto named = [&](const std::string& name) { return std::string(spectrum).replace(spectrum.find("NAME"), 4, name); };
        SceneNode root = translated("<shape type=\"rectangle\"><emitter type=\"area\">" + named("radiance") + "</emitter></shape>\n"
                                    "<emitter type=\"point\">" + named("intensity") + "</emitter>");
        const Rgb area = root.child("shapes").elements()[0].getRgb("emission");
        const Rgb point = root.child("lights").elements()[0].getRgb("intensity");
        CHECK((point.r == area.r && point.g == area.g && point.b == area.b));
        const double brightest = std::max({double(c["rgb"][0]), double(c["rgb"][1]), double(c["rgb"][2])});
        for (int k = 0; k < 3; ++k) {
            const double ours = k == 0 ? area.r : k == 1 ? area.g : area.b, theirs = c["rgb"][k], error = c["standard_error"][k];
            INFO("channel " << k << ": spbpm " << ours << ", Mitsuba " << theirs << " +- " << error);
            CHECK(std::abs(ours - theirs) <= 4 * error);
            CHECK(error <= 1e-3 * brightest);  // the power to see 0.4 % of the colour
        }
    }
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"diffuse\">\n<spectrum type=\"blackbody\" name=\"reflectance\">"
                       "<float name=\"temperature\" value=\"3000\"/></spectrum></bsdf></shape>"),
               Contains("scene.xml:10:") && Contains("reflectance") && Contains("a blackbody spectrum is light"));
    CHECK_THAT(errorOf("<emitter type=\"constant\"><spectrum type=\"blackbody\" name=\"radiance\"/></emitter>"),
               Contains("scene.xml:9:") && Contains("give the blackbody's <float name=\"temperature\">"));
    CHECK_THAT(errorOf("<emitter type=\"constant\"><spectrum type=\"blackbody\" name=\"radiance\">"
                       "<float name=\"temperature\" value=\"3000\"/><float name=\"lambda_min\" value=\"400\"/></spectrum></emitter>"),
               Contains("a blackbody has no parameter 'lambda_min'"));
    CHECK_THAT(errorOf("<emitter type=\"constant\"><spectrum type=\"blackbody\" name=\"radiance\">"
                       "<float name=\"temperature\" value=\"-5\"/></spectrum></emitter>"),
               Contains("the temperature must be positive"));
    CHECK_THAT(errorOf("<emitter type=\"constant\"><spectrum type=\"d65\" name=\"radiance\"/></emitter>"),
               Contains("does not read the spectrum plugin 'd65'"));
}

TEST_CASE("Mitsuba XML: a light's to_world places it as Mitsuba places it", "[mitsuba]") {
    SceneNode lights = translated("<shape type=\"cube\"/>\n"
                                  "<emitter type=\"spot\"><transform name=\"to_world\">"
                                  "<lookat origin=\"0, 4, 0\" target=\"0, 0, 0\" up=\"0, 0, 1\"/></transform>"
                                  "<float name=\"cutoff_angle\" value=\"30\"/></emitter>\n"
                                  "<emitter type=\"directional\"><vector name=\"direction\" x=\"0\" y=\"-1\" z=\"0\"/></emitter>\n"
                                  "<emitter type=\"point\"><point name=\"position\" x=\"1\" y=\"2\" z=\"3\"/></emitter>")
                           .child("lights");
    auto l = lights.elements();
    CHECK(l[0].getVec3("position").y == Approx(4));
    CHECK(l[0].getVec3("target").y == Approx(3));  // one unit down the axis
    CHECK(l[0].getNumber("cutoff_angle") == 30);
    CHECK(l[1].getVec3("direction").y == -1);
    CHECK(l[2].getVec3("position").z == 3);
}

TEST_CASE("Mitsuba XML: what spbpm does not render is an error naming the file, line and element", "[mitsuba]") {
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"principledthin\"/></shape>"),
               Contains("scene.xml:9:") && Contains("<bsdf type=\"principledthin\">") &&
                   Contains("does not render the BSDF 'principledthin'"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"twosided\">\n<bsdf type=\"principled\"><float name=\"spec_trans\" value=\"0.4\"/>"
                       "</bsdf></bsdf></shape>"),
               Contains("scene.xml:10:") && Contains("<bsdf type=\"principled\">") && Contains("cannot be inside a twosided"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughconductor\"><float name=\"alpha_u\" value=\"0.1\"/>"
                       "<float name=\"alpha\" value=\"0.3\"/></bsdf></shape>"),
               Contains("scene.xml:9:") && Contains("give alpha, or alpha_u and alpha_v, not both"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughdielectric\"><float name=\"alpha_u\" value=\"0.1\"/></bsdf></shape>"),
               Contains("give both alpha_u and alpha_v"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughplastic\"><float name=\"alpha_u\" value=\"0.1\"/>"
                       "<float name=\"alpha_v\" value=\"0.3\"/></bsdf></shape>"),
               Contains("<bsdf type=\"roughplastic\">.alpha_u") && Contains("does not support this parameter"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughdielectric\"><string name=\"distribution\" value=\"phong\"/></bsdf></shape>"),
               Contains("<bsdf type=\"roughdielectric\">.distribution") && Contains("beckmann or ggx"));
    CHECK_THAT(errorOf("<shape type=\"cube\">\n<bsdf type=\"diffuse\"><float name=\"roughness\" value=\"1\"/></bsdf></shape>"),
               Contains("scene.xml:10:") && Contains("<bsdf type=\"diffuse\">.roughness") &&
                   Contains("does not support this parameter"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughplastic\"><texture name=\"alpha\" type=\"bitmap\"/></bsdf></shape>"),
               Contains("nested <texture type=\"bitmap\"> as 'alpha'"));
    CHECK_THAT(errorOf("<shape type=\"cube\">\n\n<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1.5, 0, 0\"/></bsdf></shape>"),
               Contains("scene.xml:11:") && Contains("<bsdf type=\"diffuse\">.reflectance") && Contains("[0, 1]"));
    CHECK_THAT(errorOf("<shape type=\"sphere\"><string name=\"radius\" value=\"big\"/></shape>"),
               Contains("<shape type=\"sphere\">.radius") && Contains("expected a <float>"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"mask\"><bsdf type=\"diffuse\"/><bsdf type=\"plastic\"/></bsdf></shape>"),
               Contains("scene.xml:9:") && Contains("<bsdf type=\"mask\">") && Contains("a mask holds one BSDF"));
    CHECK_THAT(errorOf("<shape type=\"cube\">\n<bsdf type=\"normalmap\"><rgb name=\"normalmap\" value=\"0.5, 0.6, 1\"/>\n"
                       "<bsdf type=\"plastic\"/></bsdf></shape>"),
               Contains("scene.xml:11:") && Contains("<bsdf type=\"plastic\">") && Contains("a BSDF of one part only"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"bumpmap\"><bsdf type=\"diffuse\"/></bsdf></shape>"),
               Contains("scene.xml:9:") && Contains("<bsdf type=\"bumpmap\">") && Contains("one texture, the height"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"normalmap\"><bsdf type=\"diffuse\"/></bsdf></shape>"),
               Contains("scene.xml:9:") && Contains("<bsdf type=\"normalmap\">") && Contains("give the normals"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"plastic\"><float name=\"alpha\" value=\"0.1\"/></bsdf></shape>"),
               Contains("<bsdf type=\"plastic\">.alpha") && Contains("does not support this parameter"));
    CHECK_THAT(errorOf("<bsdf type=\"twosided\" id=\"loop\"><bsdf type=\"mask\"><ref id=\"loop\"/></bsdf></bsdf>"
                       "<shape type=\"cube\"><ref id=\"loop\"/></shape>"),
               Contains("scene.xml:9:") && Contains("the reference to 'loop' makes an object contain itself"));
    CHECK_THAT(errorOf("<shape type=\"cube\"/><shiny/>"), Contains("scene.xml:9:") && Contains("unknown element <shiny>"));
    CHECK_THAT(errorOf("<shape type=\"cube\" colour=\"red\"/>"), Contains("unknown attribute 'colour'"));
    CHECK_THAT(errorOf("<shape type=\"cube\">"), Contains("XML syntax"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><transform name=\"to_world\"><skew/></transform></shape>"),
               Contains("unknown transform operation <skew>"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><transform name=\"to_world\"><scale value=\"0\"/></transform></shape>"),
               Contains("<scale"));
    CHECK_THAT(errorOf("<shape type=\"cube\"/><emitter type=\"projector\"/>"), Contains("does not render the emitter 'projector'"));
    CHECK_THAT(errorOf("<shape type=\"cube\"/><emitter type=\"envmap\"/>"), Contains("<emitter type=\"envmap\">") && Contains("give the map as"));
    const auto medium = [](const std::string& inside) {
        return "<shape type=\"cube\"><bsdf type=\"null\"/><medium type=\"heterogeneous\" name=\"interior\">\n" + inside +
               "</medium></shape>";
    };
    CHECK_THAT(errorOf(medium("<float name=\"sigma_t\" value=\"2\"/>")),
               Contains("scene.xml:9:") && Contains("<medium type=\"heterogeneous\">") &&
                   Contains("give sigma_t as a <volume type=\"gridvolume\""));
    const std::string plume = "<volume type=\"gridvolume\" name=\"sigma_t\"><string name=\"filename\" value=\"" +
                              std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/mitsuba/plume.vol\"/>";
    CHECK_THAT(errorOf(medium(plume + "</volume><volume type=\"gridvolume\" name=\"albedo\"/>")),
               Contains("an albedo <volume> is not supported"));
    CHECK_THAT(errorOf(medium(plume + "<string name=\"filter_type\" value=\"nearest\"/></volume>")),
               Contains("scene.xml:10:") && Contains("<volume type=\"gridvolume\">") && Contains("filter_type 'nearest' is not supported"));
    CHECK_THAT(errorOf(medium(plume + "<string name=\"wrap_mode\" value=\"repeat\"/></volume>")),
               Contains("wrap_mode 'repeat' is not supported"));
    const std::string smoke = "<volume type=\"gridvolume\" name=\"sigma_t\"><string name=\"filename\" value=\"" +
                              std::string(SPBPM_SOURCE_DIR) + "/scenes/smoke/smoke.vdb\"/>";
    CHECK_THAT(errorOf(medium(smoke + "<boolean name=\"use_grid_bbox\" value=\"true\"/></volume>")),
               Contains("use_grid_bbox is for .vol files"));
    CHECK_THAT(errorOf(medium(smoke + "<string name=\"wrap_mode\" value=\"clamp\"/></volume>")),
               Contains("a .vdb grid is zero outside its active voxels"));
    CHECK_THAT(errorOf(medium(smoke + "<string name=\"grid\" value=\"heat\"/></volume>")),
               Contains("grid 'heat': the file holds no grid of that name"));
    CHECK_THAT(errorOf(medium("<volume type=\"constvolume\" name=\"sigma_t\"/>")),
               Contains("does not render the volume 'constvolume' (it reads gridvolume)"));
    CHECK_THAT(errorOf(medium("<volume type=\"gridvolume\" name=\"sigma_t\">\n<string name=\"filename\" value=\"none.vol\"/></volume>")),
               Contains("scene.xml:11:") && Contains("none.vol: no such file"));
    CHECK_THAT(errorOfText("<scene><shape type=\"cube\"/></scene>"), Contains("version"));
    CHECK_THAT(errorOfText("<scene version=\"3.0.0\"><shape type=\"cube\"/><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
                           "<film type=\"hdrfilm\"><rfilter type=\"lanczos\"/></film></sensor></scene>"),
               Contains("does not render the reconstruction filter 'lanczos'"));
    CHECK_THAT(errorOfText("<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>"), Contains("no <sensor>"));
}

TEST_CASE("Mitsuba XML: a bare diffuse, conductor or plastic is black from the back, twosided reflects on both sides", "[mitsuba]") {
    // The camera sees the back of a wall (front +z, away from it), lit by a point
    // light on the camera's side: Mitsuba renders it black unless it is twosided.
    auto meanOf = [](const std::string& bsdf, IntegratorType integrator) {
        auto scene = Scene::fromText(
            "<scene version=\"3.0.0\"><sensor type=\"perspective\"><float name=\"fov\" value=\"60\"/>"
            "<film type=\"hdrfilm\"><integer name=\"width\" value=\"8\"/><integer name=\"height\" value=\"8\"/></film>"
            "</sensor><shape type=\"rectangle\"><transform name=\"to_world\"><scale value=\"4\"/><translate z=\"2\"/>"
            "</transform>" + bsdf + "</shape>"
            "<emitter type=\"point\"><point name=\"position\" x=\"0\" y=\"0\" z=\"1\"/></emitter></scene>",
            kXmlPath);
        RenderSettings settings = RenderSettings::ofScene(*scene);
        settings.integrator = integrator;
        settings.threads = 2;
        FilmAccumulator film(8, 8);
        RayCounts counts;
        TimeSplit time;
        makeIntegrator(*scene, settings, 2)->render(0, 4, film, counts, time);
        double sum = 0;
        const FloatImage image = film.image();
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) sum += luminance(image.at(x, y));
        return sum / 64;
    };
    for (IntegratorType integrator : {IntegratorType::PathTracer, IntegratorType::Spbpm}) {
        INFO(int(integrator));
        CHECK(meanOf("<bsdf type=\"diffuse\"/>", integrator) == 0);
        CHECK(meanOf("<bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf>", integrator) > 0.01);
        CHECK(meanOf("<bsdf type=\"plastic\"/>", integrator) == 0);
        CHECK(meanOf("<bsdf type=\"twosided\"><bsdf type=\"plastic\"/></bsdf>", integrator) > 0.01);
        // a mask's hole is two-sided, its surface as its BSDF
        CHECK(meanOf("<bsdf type=\"mask\"><bsdf type=\"diffuse\"/></bsdf>", integrator) == 0);
        CHECK(meanOf("<bsdf type=\"mask\"><bsdf type=\"twosided\"><bsdf type=\"diffuse\"/></bsdf></bsdf>", integrator) > 0.01);
    }
}

TEST_CASE("the project's XML scenes render the images of their YAML twins", "[mitsuba]") {
    // (not the smoke: a rounding-level difference of a point in the grid flips
    // some of delta tracking's null collisions, and those paths go elsewhere; the
    // smoke's twins are compared as scenes below)
    for (const char* name : {"cornell-box", "cornell-caustics", "fog-box"}) {
        INFO(name);
        const std::string folder = std::string(SPBPM_SOURCE_DIR) + "/scenes/" + name;
        auto xml = Scene::load(folder + "/scene.xml", {{"resx", "48"}, {"resy", "48"}});
        auto yaml = test::loadProjectScene(std::string("scenes/") + name + "/scene.yaml", 48);
        FloatImage images[2];
        for (int k = 0; k < 2; ++k) {
            const Scene& scene = k == 0 ? *xml : *yaml;
            RenderSettings settings = RenderSettings::ofScene(scene);
            settings.integrator = IntegratorType::PathTracer;  // the same paths through the same scene: the same image
            settings.threads = 2;
            FilmAccumulator film(48, 48);
            RayCounts counts;
            TimeSplit time;
            makeIntegrator(scene, settings, 2)->render(0, 4, film, counts, time);
            images[k] = film.image();
        }
        // Mitsuba's near clip moves each camera ray's start a little along it: rounding, no more
        CHECK(relativeRmsError(images[0], images[1]) < 1e-4);
        CHECK(RenderSettings::ofScene(*xml).maxDepth == RenderSettings::ofScene(*yaml).maxDepth);
    }
}

TEST_CASE("the smoke's XML twin is its YAML scene: the same shapes, and the same medium at every point", "[mitsuba]") {
    const std::string folder = std::string(SPBPM_SOURCE_DIR) + "/scenes/smoke";
    auto xml = Scene::load(folder + "/scene.xml", {{"resx", "48"}, {"resy", "48"}});
    auto yaml = test::loadProjectScene("scenes/smoke/scene.yaml", 48);
    REQUIRE(xml->shapes.size() == yaml->shapes.size());
    for (size_t i = 0; i < xml->shapes.size(); ++i) {
        const Bounds3 a = xml->shapes[i].bounds(), b = yaml->shapes[i].bounds();
        CHECK(length(a.lower - b.lower) < 1e-5f);
        CHECK(length(a.upper - b.upper) < 1e-5f);
    }
    REQUIRE(xml->media.size() == 1);
    REQUIRE(yaml->media.size() == 1);
    CHECK(xml->media[0]->phase().g() == yaml->media[0]->phase().g());
    Rng rng(12);
    int inside = 0, differ = 0;
    for (int k = 0; k < 20000; ++k) {
        const Vec3 p(-0.8f + 1.6f * rng.uniform(), -0.2f + 0.9f * rng.uniform(), -0.8f + 1.6f * rng.uniform());
        const MediumCoefficients a = xml->media[0]->at(p), b = yaml->media[0]->at(p);
        inside += a.sigmaT.g > 0;
        differ += !(a.sigmaT.r == b.sigmaT.r && a.sigmaT.g == b.sigmaT.g && a.sigmaS.b == b.sigmaS.b);
    }
    CHECK(differ == 0);
    CHECK(inside > 1000);  // the points met the cloud
}

namespace {

// A unit cube [-1, 1]^3 with outward windings, its 8 corners shared: as OBJ, and as PLY.
const char* kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
const char* kCubePlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 6\nproperty list uchar int vertex_indices\nend_header\n";
const char* kCubePlyBody =
    "-1 -1 -1\n1 -1 -1\n1 1 -1\n-1 1 -1\n-1 -1 1\n1 -1 1\n1 1 1\n-1 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";

const TriangleMesh& meshOf(const Scene& scene, size_t i) { return std::get<TriangleMesh>(scene.shapes.at(i).geometry); }

/// Every triangle's winding faces away from the origin (the cube's outside).
bool windsOutwards(const TriangleMesh& m) {
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        if (dot(cross(b - a, c - a), a + b + c) <= 0) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("meshes: OBJ and PLY (ASCII and binary) read as Mitsuba reads them, normals computed by angle", "[mitsuba]") {
    test::TempDir dir;
    test::writeText((dir.path / "cube.obj").string(), kCubeObj);
    test::writeText((dir.path / "cube.ply").string(), std::string(kCubePlyHeader) + kCubePlyBody);
    // the same cube in binary little-endian PLY
    std::string binary = std::regex_replace(kCubePlyHeader, std::regex("ascii"), "binary_little_endian");
    const float corners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
    binary.append(reinterpret_cast<const char*>(corners), sizeof corners);
    const int32_t faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
    for (const auto& f : faces) {
        binary.push_back(char(4));
        binary.append(reinterpret_cast<const char*>(f), sizeof f);
    }
    test::writeText((dir.path / "binary.ply").string(), binary);
    test::writeText((dir.path / "broken.ply").string(), "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");

    const std::string yamlPath = (dir.path / "scene.yaml").string();
    auto scene = Scene::fromText("camera: {fov: 40}\nshapes:\n"
                                 "  - {type: obj, file: cube.obj}\n"
                                 "  - {type: obj, file: cube.obj, compute_normals: true}\n"
                                 "  - {type: ply, file: cube.ply, compute_normals: true}\n"
                                 "  - {type: ply, file: binary.ply, compute_normals: true}\n"
                                 "  - {type: ply, file: binary.ply, compute_normals: true, face_normals: true}\n",
                                 yamlPath);
    CHECK(meshOf(*scene, 0).positions.size() == 8);  // the file's distinct vertices
    CHECK(meshOf(*scene, 0).triangleCount() == 12);  // quads split in two
    CHECK(meshOf(*scene, 0).normals.empty());        // none in the file: flat
    for (size_t i = 1; i <= 3; ++i) {
        INFO("shape " << i);
        const TriangleMesh& m = meshOf(*scene, i);
        REQUIRE(m.positions.size() == 8);
        CHECK(m.triangleCount() == 12);
        CHECK(windsOutwards(m));
        REQUIRE(m.normals.size() == 8);
        // each corner meets three faces at right angles: the diagonal
        for (size_t v = 0; v < 8; ++v) CHECK(dot(m.normals[v], normalize(m.positions[v])) == Approx(1).epsilon(1e-5));
    }
    CHECK(meshOf(*scene, 4).normals.empty());

    auto errorOfShape = [&](const std::string& shape) -> std::string {
        try {
            Scene::fromText("camera: {fov: 40}\nshapes: [" + shape + "]\n", yamlPath);
        } catch (const SceneError& e) {
            return e.what();
        }
        return "no error";
    };
    CHECK_THAT(errorOfShape("{type: ply, file: broken.ply}"), Contains("shapes[0].file") && Contains("broken.ply"));
    CHECK_THAT(errorOfShape("{type: ply, file: missing.ply}"), Contains("missing.ply") && Contains("not a file"));
    CHECK_THAT(errorOfShape("{type: ply, file: .}"), Contains("not a file"));
    // a damaged file on which assimp 5.2.5's reader loops forever: refused at once
    CHECK_THAT(errorOfShape("{type: ply, file: " + std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/corrupt-ply-hang.ply}"),
               Contains("corrupt-ply-hang.ply"));

    // Mitsuba computes the normals a mesh file lacks, unless face_normals
    test::writeText((dir.path / "scene.xml").string(),
                    sceneXml("<shape type=\"ply\"><string name=\"filename\" value=\"cube.ply\"/></shape>\n"
                             "<shape type=\"obj\"><string name=\"filename\" value=\"cube.obj\"/>"
                             "<boolean name=\"face_normals\" value=\"true\"/></shape>"));
    auto xml = Scene::load((dir.path / "scene.xml").string());
    CHECK(meshOf(*xml, 0).normals.size() == 8);
    CHECK(meshOf(*xml, 1).normals.empty());
}

TEST_CASE("meshes: Mitsuba's serialized files, versions 3 and 4, any mesh of a file; a damaged one is an error", "[mitsuba]") {
    // tests/scenes/make_serialized.py wrote them; Mitsuba 3 reads the same counts and areas.
    const std::string source = std::string(SPBPM_SOURCE_DIR) + "/tests/scenes/";
    auto scene = Scene::fromText("camera: {fov: 40}\nshapes:\n"
                                 "  - {type: serialized, file: two-meshes.serialized}\n"
                                 "  - {type: serialized, file: two-meshes.serialized, shape_index: 1, compute_normals: true}\n"
                                 "  - {type: serialized, file: two-meshes.serialized, face_normals: true}\n"
                                 "  - {type: serialized, file: quad-v3.serialized}\n",
                                 source + "scene.yaml");
    const TriangleMesh& octahedron = meshOf(*scene, 0);
    CHECK(octahedron.positions.size() == 6);
    CHECK(octahedron.triangleCount() == 8);
    CHECK(octahedron.normals.size() == 6);  // the file's, in single precision
    CHECK(windsOutwards(octahedron));
    CHECK(scene->shapes[0].area() == Approx(4 * std::sqrt(3.0)).epsilon(1e-6));  // Mitsuba: 6.928203
    const TriangleMesh& tetrahedron = meshOf(*scene, 1);  // double precision, texture coordinates skipped
    CHECK(tetrahedron.positions.size() == 4);
    CHECK(tetrahedron.triangleCount() == 4);
    CHECK(tetrahedron.normals.size() == 4);  // computed, as Mitsuba computes them
    CHECK(scene->shapes[1].area() == Approx(4.618801593780518).epsilon(1e-6));  // Mitsuba's
    CHECK(meshOf(*scene, 2).normals.empty());
    CHECK(meshOf(*scene, 3).triangleCount() == 2);
    CHECK(scene->shapes[3].area() == Approx(1));

    test::TempDir dir;
    const std::string good = test::readText(source + "two-meshes.serialized");
    auto errorOfFile = [&](const std::string& bytes, int index = 0) -> std::string {
        test::writeText((dir.path / "m.serialized").string(), bytes);
        try {
            Scene::fromText("camera: {fov: 40}\nshapes: [{type: serialized, file: m.serialized, shape_index: " + std::to_string(index) + "}]\n",
                            (dir.path / "scene.yaml").string());
        } catch (const SceneError& e) {
            return e.what();
        }
        return "no error";
    };
    CHECK_THAT(errorOfFile(good, 2), Contains("shapes[0].file") && Contains("shape_index 2 is past its 2 meshes"));
    CHECK_THAT(errorOfFile("PLY"), Contains("too short"));
    CHECK_THAT(errorOfFile("\x1c\x05\x04\x00" + good.substr(4)), Contains("no 0x041C header"));
    CHECK_THAT(errorOfFile(good.substr(0, 60)), Contains("damaged"));  // the first mesh's stream cut short
    std::string flipped = good;
    flipped[20] = char(flipped[20] ^ 0x55);  // inside the first mesh's compressed data
    CHECK_THAT(errorOfFile(flipped), Contains("m.serialized"));
    std::string dictionary = good;
    dictionary[dictionary.size() - 5] = char(0x7f);  // the second mesh's offset far past the end
    CHECK_THAT(errorOfFile(dictionary, 1), Contains("past the file's end"));
}

TEST_CASE("Mitsuba XML: a scene named relative to the working folder finds its meshes", "[mitsuba]") {
    // Mitsuba resolves a filename against the folder of the file that names it;
    // the scene named by a relative path must not resolve it twice.
    const auto before = std::filesystem::current_path();
    std::filesystem::current_path(SPBPM_SOURCE_DIR);
    std::string error;
    try {
        auto scene = Scene::load("tests/scenes/mitsuba/surfaces.xml");
        CHECK(scene->shapes.size() > 10);
    } catch (const std::exception& e) {
        error = e.what();
    }
    std::filesystem::current_path(before);
    CHECK(error.empty());
}

TEST_CASE("Mitsuba 3's own renders of the plugin scenes: spbpm's path tracer agrees block by block", "[mitsuba][agreement]") {
    // tests/scenes/mitsuba/*.xml use every plugin and parameter spbpm reads; Mitsuba
    // rendered them (bench/references/render_xml_reference.py). The path tracer
    // renders what Mitsuba's does (neither sees caustics of point lights).
    // bumpy's glass ball under the light makes rare bright paths: more of them (at 1024, one block came out at 4.2 sigma)
    const std::pair<const char*, int> scenes[] = {{"surfaces", 1024}, {"media", 1024},   {"glossy", 1024}, {"textures", 1024},
                                                  {"environment", 1024}, {"layered", 1024}, {"bumpy", 2048},
                                                  {"volumes", 1024}, {"principled", 1024}};
    for (const auto& [name, iterations] : scenes) {
        INFO(name);
        const std::string source = std::string(SPBPM_SOURCE_DIR);
        auto scene = Scene::load(source + "/tests/scenes/mitsuba/" + name + ".xml");
        const nlohmann::json record = nlohmann::json::parse(test::readText(source + "/tests/references/mitsuba/" + name + ".json"));
        test::BlockEstimates mitsuba;
        mitsuba.blocksX = record.at("blocks_x");
        mitsuba.blocksY = record.at("blocks_y");
        for (size_t b = 0; b < record.at("block_luminance").size(); ++b)
            mitsuba.blocks.push_back({record["block_luminance"][b], record["block_standard_error"][b]});
        mitsuba.whole = {record.at("luminance"), record.at("luminance_standard_error")};
        RenderSettings settings = RenderSettings::ofScene(*scene);
        settings.integrator = IntegratorType::PathTracer;
        settings.threads = 2;
        const test::BlockEstimates ours = test::renderBlocks(*scene, settings, iterations, record.at("block"), {}, std::nullopt, 32);
        REQUIRE(ours.blocks.size() == mitsuba.blocks.size());
        test::checkEstimatesAgree(ours, mitsuba, "spbpm", "Mitsuba");  // the power to see 2 % in a block
    }
}
