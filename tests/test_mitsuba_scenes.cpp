// Tests of renderer/scene/mitsuba: Mitsuba 3's XML scene language (defaults and
// defines, includes, ids and references, typed parameters, transforms), each
// plugin's translation with Mitsuba's names and defaults, the errors that name
// file, line and element, and the project's XML scenes against their YAML twins.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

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
                                "<bsdf type=\"dielectric\" id=\"water\"><string name=\"int_ior\" value=\"water\"/></bsdf>\n"
                                "<medium type=\"homogeneous\" id=\"fog\"><phase type=\"hg\"/></medium>\n"
                                "<shape type=\"cube\"><ref id=\"glass\"/><ref name=\"interior\" id=\"fog\"/></shape>\n"
                                "<shape type=\"cube\"><ref id=\"water\"/></shape>");
    SceneNode glass = root.child("materials").child("glass");
    CHECK(glass.getNumber("ior") == Approx(1.5046));   // bk7
    CHECK(glass.getNumber("ext_ior") == Approx(1.00028));  // air
    CHECK(root.child("materials").child("water").getNumber("ior") == Approx(1.333));
    SceneNode fog = root.child("media").child("fog");
    CHECK(fog.getRgb("albedo").g == Approx(0.75f));
    CHECK(fog.child("phase").getNumber("g") == Approx(0.8));
    CHECK(root.child("render").getNumber("max_depth") == 65535);  // Mitsuba's -1: no limit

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
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"roughconductor\"/></shape>"),
               Contains("scene.xml:9:") && Contains("<bsdf type=\"roughconductor\">") &&
                   Contains("does not render the BSDF 'roughconductor'"));
    CHECK_THAT(errorOf("<shape type=\"cube\">\n<bsdf type=\"diffuse\"><float name=\"roughness\" value=\"1\"/></bsdf></shape>"),
               Contains("scene.xml:10:") && Contains("<bsdf type=\"diffuse\">.roughness") &&
                   Contains("does not support this parameter"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><bsdf type=\"diffuse\"><texture name=\"reflectance\" type=\"bitmap\"/></bsdf></shape>"),
               Contains("nested <texture type=\"bitmap\"> as 'reflectance'"));
    CHECK_THAT(errorOf("<shape type=\"cube\">\n\n<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"1.5, 0, 0\"/></bsdf></shape>"),
               Contains("scene.xml:11:") && Contains("<bsdf type=\"diffuse\">.reflectance") && Contains("[0, 1]"));
    CHECK_THAT(errorOf("<shape type=\"sphere\"><string name=\"radius\" value=\"big\"/></shape>"),
               Contains("<shape type=\"sphere\">.radius") && Contains("expected a <float>"));
    CHECK_THAT(errorOf("<shape type=\"cube\"/><shiny/>"), Contains("scene.xml:9:") && Contains("unknown element <shiny>"));
    CHECK_THAT(errorOf("<shape type=\"cube\" colour=\"red\"/>"), Contains("unknown attribute 'colour'"));
    CHECK_THAT(errorOf("<shape type=\"cube\">"), Contains("XML syntax"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><transform name=\"to_world\"><skew/></transform></shape>"),
               Contains("unknown transform operation <skew>"));
    CHECK_THAT(errorOf("<shape type=\"cube\"><transform name=\"to_world\"><scale value=\"0\"/></transform></shape>"),
               Contains("<scale"));
    CHECK_THAT(errorOf("<shape type=\"cube\"/><emitter type=\"envmap\"/>"), Contains("does not render the emitter 'envmap'"));
    CHECK_THAT(errorOfText("<scene version=\"0.6.0\"><shape type=\"cube\"/></scene>"), Contains("Mitsuba 0.x scene"));
    CHECK_THAT(errorOfText("<scene><shape type=\"cube\"/></scene>"), Contains("version"));
    CHECK_THAT(errorOfText("<scene version=\"3.0.0\"><shape type=\"cube\"/><sensor type=\"perspective\"><float name=\"fov\" value=\"40\"/>"
                           "<film type=\"hdrfilm\"><rfilter type=\"lanczos\"/></film></sensor></scene>"),
               Contains("does not render the reconstruction filter 'lanczos'"));
    CHECK_THAT(errorOfText("<scene version=\"3.0.0\"><shape type=\"cube\"/></scene>"), Contains("no <sensor>"));
}

TEST_CASE("the project's XML scenes render the images of their YAML twins", "[mitsuba]") {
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
