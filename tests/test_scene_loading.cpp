// Tests of renderer/scene (the scene-file contract of docs/scene-format.md):
// loader errors with file:line:col and key path, transforms, shapes and their front
// normals, the camera, the render settings, and the project's own scene files.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <memory>
#include <sstream>
#include <string>
#include <variant>

#include "core/transform.h"
#include "geometry/geometry.h"
#include "geometry/shape.h"
#include "scene/camera.h"
#include "integrators/render_settings.h"
#include "scene/scene.h"
#include "core/scene_error.h"
#include "core/scene_node.h"

using namespace spbpm;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

const std::string kScenePath = "/tmp/some/scene.yaml";
const std::string kCamera = "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}";

// Lines joined with '\n': line i of the list is line i + 1 of the YAML text, so
// the expected line:column of a message can be read off the literal.
std::string lines(std::initializer_list<const char*> ls) {
    std::string s;
    for (const char* l : ls) s += std::string(l) + "\n";
    return s;
}

std::string str(Vec3 v) {
    std::ostringstream s;
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

void requireNear(Vec3 a, Vec3 b, double eps = 1e-5) {
    INFO(str(a) << " vs expected " << str(b));
    REQUIRE(std::abs(a.x - b.x) <= eps);
    REQUIRE(std::abs(a.y - b.y) <= eps);
    REQUIRE(std::abs(a.z - b.z) <= eps);
}

// The message of the SceneError that loading `text`, and reading its render
// settings, throws (fails if none is thrown).
std::string errorOf(const std::string& text, const std::string& file = kScenePath) {
    try {
        RenderSettings::ofScene(*Scene::fromText(text, file));
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no SceneError thrown for:\n" << text);
    return {};
}

// The message of the SceneError that parsing the transform list under `t:` throws.
std::string transformErrorOf(const std::string& list) {
    try {
        SceneNode::parse("t: " + list + "\n", kScenePath).child("t").asTransform();
    } catch (const SceneError& e) {
        return e.what();
    }
    FAIL("no SceneError thrown for " << list);
    return {};
}

Transform parseTransform(const std::string& list) {
    return SceneNode::parse("t: " + list + "\n", kScenePath).child("t").asTransform();
}

std::unique_ptr<Scene> load(const std::string& text, const std::string& file = kScenePath) {
    return Scene::fromText(text, file);
}

// A scene of the given shape lines (each "  - {...}") under the default camera.
std::unique_ptr<Scene> loadShapes(std::initializer_list<const char*> shapeLines, const std::string& file = kScenePath) {
    std::string text = kCamera + "\nshapes:\n";
    for (const char* l : shapeLines) text += std::string(l) + "\n";
    return Scene::fromText(text, file);
}

SurfaceHit hitOf(const Scene& scene, Vec3 o, Vec3 d) {
    auto hit = scene.geometry->intersect(Ray{o, d});
    INFO("ray from " << str(o) << " along " << str(d));
    REQUIRE(hit.has_value());
    return *hit;
}

// A fresh empty folder, removed with everything in it at scope exit.
struct TempDir {
    fs::path path;
    TempDir() {
        static int counter = 0;
        path = fs::temp_directory_path() /
               ("spbpm-test-scene-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
    std::string file(const std::string& name) const { return (path / name).string(); }
    void write(const std::string& name, const std::string& text) const {
        fs::create_directories((path / name).parent_path());
        std::ofstream(path / name) << text;
    }
};

const TriangleMesh& meshOf(const Shape& s) {
    REQUIRE(std::holds_alternative<TriangleMesh>(s.geometry));
    return std::get<TriangleMesh>(s.geometry);
}

Vec3 triangleNormal(const TriangleMesh& m, size_t i) {
    Vec3 a = m.positions[m.indices[3 * i]], b = m.positions[m.indices[3 * i + 1]], c = m.positions[m.indices[3 * i + 2]];
    return normalize(cross(b - a, c - a));
}

// The Cornell box of the spec's last section (walls, light and the two boxes).
const std::string kCornellBox = lines({
    "camera:",
    "  type: perspective",
    "  fov: 39.3077",
    "  fov_axis: smaller",
    "  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0], up: [0, 1, 0]}",
    "film: {width: 256, height: 256}",
    "materials:",
    "  white: {type: diffuse, reflectance: [0.885809, 0.698859, 0.666422]}",
    "  green: {type: diffuse, reflectance: [0.105421, 0.37798, 0.076425]}",
    "  red:   {type: diffuse, reflectance: [0.570068, 0.0430135, 0.0443706]}",
    "shapes:",
    "  - {name: floor,   type: rectangle, material: white, transform: [{translate: [0, -1, 0]}, {rotate: {axis: [1, 0, 0], angle: -90}}]}",
    "  - {name: ceiling, type: rectangle, material: white, transform: [{translate: [0, 1, 0]}, {rotate: {axis: [1, 0, 0], angle: 90}}]}",
    "  - {name: back,    type: rectangle, material: white, transform: [{translate: [0, 0, -1]}]}",
    "  - {name: green,   type: rectangle, material: green, transform: [{translate: [1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: -90}}]}",
    "  - {name: red,     type: rectangle, material: red,   transform: [{translate: [-1, 0, 0]}, {rotate: {axis: [0, 1, 0], angle: 90}}]}",
    "  - name: light",
    "    type: rectangle",
    "    material: white",
    "    transform: [{translate: [0, 0.99, 0.01]}, {rotate: {axis: [1, 0, 0], angle: 90}}, {scale: [0.23, 0.19, 0.19]}]",
    "    emission: [18.387, 13.9873, 6.75357]",
    "  - {name: small-box, type: cube, material: white, transform: [{translate: [0.335, -0.7, 0.38]}, {rotate: {axis: [0, 1, 0], angle: -17}}, {scale: 0.3}]}",
    "  - {name: large-box, type: cube, material: white, transform: [{translate: [-0.33, -0.4, -0.28]}, {rotate: {axis: [0, 1, 0], angle: 18.25}}, {scale: [0.3, 0.61, 0.3]}]}",
});

}  // namespace

// ---------------------------------------------------------------------------
// 1. Loader errors: file:line:col: key.path: reason

TEST_CASE("a valid minimal scene loads", "[scene][errors]") {
    auto scene = load(lines({
        "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
        "shapes:",
        "  - {type: rectangle}",
    }));
    REQUIRE(scene->shapes.size() == 1);
    REQUIRE(scene->lights.empty());
    REQUIRE(scene->film.width == 256);
    REQUIRE(scene->film.height == 256);
}

TEST_CASE("an unknown top-level key names its position", "[scene][errors]") {
    std::string e = errorOf(lines({
        "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
        "shapes:",
        "  - {type: rectangle}",
        "lighting: []",
    }));
    REQUIRE_THAT(e, Contains("/tmp/some/scene.yaml:4:1: lighting: unknown key"));

    // a misspelt required key is reported as what it is, not as the missing one
    e = errorOf(lines({
        "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
        "shapez:",
        "  - {type: rectangle}",
    }));
    REQUIRE_THAT(e, Contains("/tmp/some/scene.yaml:2:1: shapez: unknown key"));
}

TEST_CASE("an unknown key inside a material, shape, camera, light, film or render block", "[scene][errors]") {
    SECTION("material") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "materials:",
            "  white:",
            "    type: diffuse",
            "    reflectance: 0.5",
            "    roughness: 0.1",
            "shapes:",
            "  - {type: rectangle, material: white}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:6:5: materials.white.roughness: unknown key"));
    }
    SECTION("shape (second in the list)") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
            "  - {type: disk, colour: 1}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:4:18: shapes[1].colour: unknown key"));
    }
    SECTION("camera") {
        std::string e = errorOf(lines({
            "camera:",
            "  fov: 40",
            "  fov_axs: x",
            "  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:3: camera.fov_axs: unknown key"));
    }
    SECTION("camera look_at") {
        std::string e = errorOf(lines({
            "camera:",
            "  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0], upp: [0, 1, 0]}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:2:53: camera.look_at.upp: unknown key"));
    }
    SECTION("light") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
            "lights:",
            "  - type: point",
            "    position: [0, 0.5, 0]",
            "    power: 2",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:7:5: lights[0].power: unknown key"));
    }
    SECTION("film") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "film: {width: 64, heigth: 64}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:2:19: film.heigth: unknown key"));
    }
    SECTION("render") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
            "render:",
            "  max_depht: 8",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:5:3: render.max_depht: unknown key"));
    }
    SECTION("transform operation") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle, transform: [{shear: 1}]}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:35: shapes[0].transform[0]: unknown transform operation 'shear'"));
    }
}

TEST_CASE("wrong value types name the key", "[scene][errors]") {
    SECTION("a string where a number is expected") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "materials:",
            "  white: {type: diffuse, reflectance: grey}",
            "shapes:",
            "  - {type: rectangle, material: white}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:39: materials.white.reflectance: expected a number, got 'grey'"));
    }
    SECTION("two numbers where a colour needs three") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "materials:",
            "  white: {type: diffuse, reflectance: [0.5, 0.5]}",
            "shapes:",
            "  - {type: rectangle, material: white}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:39: materials.white.reflectance: expected a colour [r, g, b]"));
    }
    SECTION("a string for the camera's fov") {
        std::string e = errorOf(lines({
            "camera: {fov: wide, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:1:15: camera.fov: expected a number, got 'wide'"));
    }
    SECTION("two numbers for a point") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:1:28: camera.look_at.origin: expected three numbers"));
    }
    SECTION("a non-list under shapes") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes: {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:2:9: shapes: expected a list"));
    }
    SECTION("a fractional film width") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "film: {width: 64.5}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:2:15: film.width: expected a whole number"));
    }
    SECTION("a number where true/false is expected") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle, two_sided: 3}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:34: shapes[0].two_sided: expected true or false"));
    }
}

TEST_CASE("out-of-range reflectances are errors", "[scene][errors]") {
    SECTION("1.2, the brief's example") {
        std::string e = errorOf(lines({
            "# A scene with one bad reflectance.",
            "camera:",
            "  look_at: {origin: [0, 0, 3.9], target: [0, 0, 0], up: [0, 1, 0]}",
            "materials:",
            "  white:",
            "    type: diffuse",
            "    reflectance: 1.2",
            "shapes:",
            "  - {type: rectangle, material: white}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:7:18: materials.white.reflectance: each component must lie in [0, 1], got 1.2"));
    }
    SECTION("one negative component") {
        std::string e = errorOf(lines({
            kCamera.c_str(),
            "materials:",
            "  white: {type: diffuse, reflectance: [0.5, -0.1, 0.5]}",
            "shapes:",
            "  - {type: rectangle, material: white}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:39: materials.white.reflectance: each component must lie in [0, 1], got -0.1"));
    }
    SECTION("a conductor's reflectance") {
        std::string e = errorOf(lines({
            kCamera.c_str(),
            "materials:",
            "  mirror: {type: conductor, reflectance: 1.5}",
            "shapes:",
            "  - {type: rectangle, material: mirror}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:3:42: materials.mirror.reflectance:"));
    }
}

TEST_CASE("a dangling material name is an error", "[scene][errors]") {
    std::string e = errorOf(lines({
        "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
        "materials:",
        "  white: {type: diffuse}",
        "shapes:",
        "  - {type: rectangle, material: whit}",
    }));
    REQUIRE_THAT(e, Contains("scene.yaml:5:33: shapes[0].material: no material is named 'whit'"));
}

TEST_CASE("an unknown type: is an error", "[scene][errors]") {
    SECTION("shape") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: torus}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:12: shapes[0].type: unknown shape type 'torus'"));
    }
    SECTION("material") {
        std::string e = errorOf(lines({kCamera.c_str(), "materials:", "  white: {type: velvet}", "shapes:",
                                       "  - {type: rectangle, material: white}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:17: materials.white.type: unknown material type 'velvet'"));
    }
    SECTION("light") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle}", "lights:", "  - {type: area}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:5:12: lights[0].type: unknown light type 'area'"));
    }
    SECTION("camera") {
        std::string e = errorOf(lines({
            "camera: {type: orthographic, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:1:16: camera.type: unknown camera type 'orthographic'"));
    }
}

TEST_CASE("YAML syntax errors name their position", "[scene][errors]") {
    SECTION("a map value where none is allowed") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "film:",
            "  width: 10",
            "  height: 20: 30",
        }));
        REQUIRE_THAT(e, Contains("/tmp/some/scene.yaml:4:13: YAML syntax:"));
    }
    SECTION("a bracket that does not match") {
        std::string e = errorOf(lines({
            "camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
            "film: {width: 10]}",
        }));
        REQUIRE_THAT(e, Contains("/tmp/some/scene.yaml:4:17: YAML syntax:"));
    }
    SECTION("a file that is not a mapping") {
        std::string e = errorOf("- 1\n- 2\n");
        REQUIRE_THAT(e, Contains("scene.yaml:1:1: the file must be a YAML mapping"));
    }
}

TEST_CASE("missing required keys are errors", "[scene][errors]") {
    SECTION("shapes") {
        std::string e = errorOf(lines({"camera: {look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}", "film: {width: 8}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:1:1: the key 'shapes' is required"));
    }
    SECTION("camera") {
        std::string e = errorOf(lines({"shapes:", "  - {type: rectangle}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:1:1: the key 'camera' is required"));
    }
    SECTION("an empty shape list") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes: []"}));
        REQUIRE_THAT(e, Contains("scene.yaml:2:9: shapes: a scene needs at least one shape"));
    }
    SECTION("a shape's type") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {material: white}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:5: shapes[0]: the key 'type' is required"));
    }
    SECTION("the camera's look_at target") {
        std::string e = errorOf(lines({"camera:", "  look_at: {origin: [0, 0, 3.9]}", "shapes:", "  - {type: rectangle}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:2:12: camera.look_at: the key 'target' is required"));
    }
    SECTION("an obj's file") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: obj}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:5: shapes[0]: the key 'file' is required"));
    }
}

TEST_CASE("a missing OBJ file names the resolved path", "[scene][errors][obj]") {
    TempDir dir;
    std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: obj, file: meshes/missing.obj}"}),
                            dir.file("scene.yaml"));
    REQUIRE_THAT(e, Contains(dir.file("scene.yaml") + ":3:23: shapes[0].file: cannot read '" +
                             dir.file("meshes/missing.obj") + "'"));
}

TEST_CASE("a missing scene file is an error naming it", "[scene][errors]") {
    TempDir dir;
    try {
        Scene::load(dir.file("nothing.yaml"));
        FAIL("no error");
    } catch (const SceneError& e) {
        REQUIRE_THAT(std::string(e.what()), Contains(dir.file("nothing.yaml")));
        REQUIRE_THAT(std::string(e.what()), Contains("cannot open"));
    }
}

TEST_CASE("a sphere takes no non-uniform scale or shear", "[scene][errors][sphere]") {
    SECTION("non-uniform scale") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:",
                                       "  - {type: sphere, radius: 0.5, transform: [{scale: [1, 2, 1]}]}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:44: shapes[0].transform: a sphere takes only rotations, translations and uniform scales"));
    }
    SECTION("a shear whose columns all have unit length") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:",
                                       "  - {type: sphere, transform: [{matrix: [1, 0, 0, 0, 0, 1, 0.6, 0, 0, 0, 0.8, 0, 0, 0, 0, 1]}]}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:31: shapes[0].transform: a sphere takes only"));
    }
    SECTION("a non-positive radius") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: sphere, radius: -0.5}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:28: shapes[0].radius:"));
        e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: sphere, radius: 0}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:28: shapes[0].radius: must be positive"));
    }
}

TEST_CASE("negative emission is an error", "[scene][errors]") {
    std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle, emission: [1, -1, 1]}"}));
    REQUIRE_THAT(e, Contains("scene.yaml:3:33: shapes[0].emission: each component must lie in [0, inf], got -1"));
    e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle}", "lights:",
                       "  - {type: point, position: [0, 0, 0], intensity: -2}"}));
    REQUIRE_THAT(e, Contains("scene.yaml:5:51: lights[0].intensity: each component must lie in [0, inf], got -2"));
}

TEST_CASE("the null material cannot emit, and a bare `type: null` means it", "[scene][errors]") {
    std::string e = errorOf(lines({kCamera.c_str(), "materials: {nothing: {type: null}}", "shapes:",
                                   "  - {type: rectangle, material: nothing, emission: 1}"}));
    REQUIRE_THAT(e, Contains("scene.yaml:4:52: shapes[0].emission: a shape with the null material has no surface to emit from"));
    auto scene = Scene::fromText(lines({kCamera.c_str(), "materials: {nothing: {type: null}}", "shapes:",
                                        "  - {type: rectangle, material: nothing}"}),
                                 kScenePath);
    REQUIRE(scene->shapes[0].material->isNull());
}

TEST_CASE("media load with their sides and the camera's medium", "[scene][media]") {
    auto scene = Scene::fromText(lines({
        "camera: {medium: air, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
        "media:",
        "  fog:  {type: homogeneous, sigma_t: [0.8, 0.8, 0.8], albedo: 0.85, phase: {type: hg, g: 0.3}}",
        "  fog2: {type: homogeneous, sigma_a: [0.1, 0.2, 0.3], sigma_s: 0.5, scale: 2}",
        "  air:  {type: homogeneous, sigma_t: 0.01}",
        "materials: {bounds: {type: null}}",
        "shapes:",
        "  - {type: cube, material: bounds, interior: fog, exterior: air}",
        "  - {type: sphere, radius: 0.1, material: bounds, interior: fog2}",
        "  - {type: rectangle}",
    }), kScenePath);
    REQUIRE(scene->media.size() == 3);
    const Medium& fog = *scene->media[0];
    REQUIRE(fog.name() == "fog");
    REQUIRE(fog.at({}).sigmaT.g == Approx(0.8f));
    REQUIRE(fog.at({}).sigmaS.g == Approx(0.68f));
    REQUIRE(fog.phase().g() == Approx(0.3f));
    REQUIRE(fog.greyExtinction());
    const Medium& fog2 = *scene->media[1];
    REQUIRE(fog2.at({}).sigmaT.b == Approx(1.6f));  // (0.3 + 0.5) * 2
    REQUIRE(fog2.at({}).sigmaS.r == Approx(1.0f));
    REQUIRE(fog2.phase().g() == 0);  // isotropic by default
    REQUIRE_FALSE(fog2.greyExtinction());
    REQUIRE(scene->cameraMedium == scene->media[2].get());
    REQUIRE(scene->shapes[0].interior == &fog);
    REQUIRE(scene->shapes[0].exterior == scene->media[2].get());
    REQUIRE(scene->shapes[1].isMediumBoundary);
    REQUIRE(scene->shapes[1].exterior == nullptr);
    REQUIRE_FALSE(scene->shapes[2].isMediumBoundary);
    // Point location: inside the sphere, inside the cube, outside both.
    REQUIRE(scene->mediumAt({0, 0, 0}) == &fog2);
    REQUIRE(scene->mediumAt({0.5f, 0.5f, 0.5f}) == &fog);
    REQUIRE(scene->mediumAt({2, 2, 2}) == scene->media[2].get());  // the cube's exterior
}

TEST_CASE("media errors name the file, line and key", "[scene][media][errors]") {
    auto mediumError = [](const char* medium) {
        return errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle}", "media:", medium}));
    };
    REQUIRE_THAT(mediumError("  fog: {type: smoke}"), Contains("scene.yaml:5:15: media.fog.type: unknown medium type 'smoke'"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, sigma_t: 1, sigma_s: 1}"),
                 Contains("media.fog.sigma_s: give either sigma_t and albedo, or sigma_a and sigma_s"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, albedo: 1.5}"), Contains("media.fog.albedo"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, sigma_t: -1}"), Contains("media.fog.sigma_t"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, sigma_t: 1, phase: {type: hg, g: 1}}"),
                 Contains("media.fog.phase.g: must lie in (-1, 1)"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, sigma_t: 1, phase: {type: rayleigh}}"),
                 Contains("media.fog.phase.type: unknown phase function type 'rayleigh'"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous, sigma_t: 1, density: 3}"), Contains("media.fog.density"));
    REQUIRE_THAT(mediumError("  fog: {type: homogeneous}"),
                 Contains("scene.yaml:5:8: media.fog: give its extinction: sigma_t (with albedo), or sigma_a and sigma_s"));
    REQUIRE_THAT(mediumError("  smoke: {type: vdb, file: missing.vdb}"),
                 Contains("media.smoke.file: /tmp/some/missing.vdb"));
    SECTION("a dangling interior") {
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: cube, interior: fog}"}));
        REQUIRE_THAT(e, Contains("scene.yaml:3:28: shapes[0].interior: no medium is named 'fog'"));
    }
    SECTION("a dangling camera medium") {
        std::string e = errorOf(lines({
            "camera: {medium: fog, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
            "shapes:",
            "  - {type: rectangle}",
        }));
        REQUIRE_THAT(e, Contains("scene.yaml:1:18: camera.medium: no medium is named 'fog'"));
    }
}

// ---------------------------------------------------------------------------
// 2. Transforms

TEST_CASE("transforms compose left to right like Mitsuba", "[scene][transform]") {
    // translate(1,2,3) * rotate(z, 90) * scale(2): (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,4,3)
    Transform m = parseTransform("[{translate: [1, 2, 3]}, {rotate: {axis: [0, 0, 1], angle: 90}}, {scale: 2}]");
    requireNear(m.point({1, 0, 0}), {1, 4, 3});
    requireNear(m.vector({1, 0, 0}), {0, 2, 0});
    // the same built in code
    Transform c = Transform::translate({1, 2, 3}) * Transform::rotate({0, 0, 1}, 90) * Transform::scale(Vec3(2));
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) REQUIRE(m.matrix()[i][j] == Approx(c.matrix()[i][j]).margin(1e-12));
    // the other order scales the translation too
    Transform r = parseTransform("[{scale: 2}, {translate: [1, 2, 3]}]");
    requireNear(r.point({0, 0, 0}), {2, 4, 6});
}

TEST_CASE("rotations are right-handed", "[scene][transform]") {
    requireNear(Transform::rotate({0, 0, 1}, 90).point({1, 0, 0}), {0, 1, 0}, 1e-6);
    requireNear(Transform::rotate({1, 0, 0}, 90).point({0, 1, 0}), {0, 0, 1}, 1e-6);
    requireNear(Transform::rotate({0, 1, 0}, 90).point({0, 0, 1}), {1, 0, 0}, 1e-6);
    // the axis need not be normalised
    requireNear(Transform::rotate({0, 0, 5}, 90).point({1, 0, 0}), {0, 1, 0}, 1e-6);
    requireNear(parseTransform("[{rotate: {axis: [0, 0, 1], angle: 90}}]").point({1, 0, 0}), {0, 1, 0}, 1e-6);
    // 120 degrees about (1,1,1) cycles the axes x -> y -> z
    requireNear(Transform::rotate({1, 1, 1}, 120).point({1, 0, 0}), {0, 1, 0}, 1e-6);
}

TEST_CASE("scale, matrix and normal transforms", "[scene][transform]") {
    SECTION("a single number scales uniformly") {
        Transform m = parseTransform("[{scale: 0.3}]");
        requireNear(m.point({1, 1, 1}), {0.3f, 0.3f, 0.3f}, 1e-7);
        requireNear(parseTransform("[{scale: [1, 2, 3]}]").point({1, 1, 1}), {1, 2, 3}, 1e-7);
    }
    SECTION("matrix is row-major") {
        Transform m = parseTransform("[{matrix: [0, 1, 0, 5,  0, 0, 1, 6,  1, 0, 0, 7,  0, 0, 0, 1]}]");
        requireNear(m.point({1, 2, 3}), {2 + 5, 3 + 6, 1 + 7});
        requireNear(m.vector({1, 2, 3}), {2, 3, 1});
        REQUIRE(m.matrix()[0][3] == 5);
        REQUIRE(m.matrix()[0][1] == 1);
    }
    SECTION("normals transform by the inverse transpose") {
        Transform m = Transform::rotate({0, 0, 1}, 30) * Transform::scale({2, 1, 1});
        Vec3 n = normalize(Vec3(1, 1, 0)), t = Vec3(1, -1, 0);  // t lies in the plane with normal n
        Vec3 n2 = m.normal(n), t2 = m.vector(t);
        REQUIRE(std::abs(dot(n2, t2)) < 1e-6);
        REQUIRE(std::abs(dot(m.normal({0, 0, 1}), m.vector({1, 0, 0}))) < 1e-6);
        // scale [2,1,1]: the plane x + y = 0 becomes x/2 + y = 0, normal (0.5, 1, 0)
        requireNear(normalize(Transform::scale({2, 1, 1}).normal(n)), normalize(Vec3(0.5f, 1, 0)), 1e-6);
        // a translation does not move normals
        requireNear(Transform::translate({4, 5, 6}).normal({0, 0, 1}), {0, 0, 1}, 0);
    }
    SECTION("inverse round trip") {
        Transform m = parseTransform(
            "[{translate: [0.3, -2, 5]}, {rotate: {axis: [1, 2, 3], angle: 37}}, {scale: [0.5, 2, 3]}, "
            "{matrix: [1, 0.2, 0, 0, 0, 1, 0, 0, 0.1, 0, 1, 0, 0, 0, 0, 1]}]");
        Vec3 p{0.7f, -0.4f, 1.9f};
        requireNear(m.inverse().point(m.point(p)), p, 1e-5);
        requireNear(m.point(m.inverse().point(p)), p, 1e-5);
        Transform id = m * m.inverse();
        for (int i = 0; i < 4; ++i)
            for (int j = 0; j < 4; ++j) REQUIRE(id.matrix()[i][j] == Approx(i == j ? 1.0 : 0.0).margin(1e-12));
        REQUIRE(m.inverse().inverse().matrix() == m.matrix());
    }
    SECTION("determinant sign marks mirroring") {
        REQUIRE(parseTransform("[{scale: [1, -1, 1]}]").determinant3() == Approx(-1));
        REQUIRE(parseTransform("[{rotate: {axis: [0, 1, 0], angle: 70}}, {scale: 2}]").determinant3() == Approx(8));
    }
}

TEST_CASE("a singular transform is an error naming the key", "[scene][transform][errors]") {
    REQUIRE_THAT(transformErrorOf("[{scale: 0}]"), Contains("scene.yaml:1:13: t[0].scale: a scale of zero is singular"));
    REQUIRE_THAT(transformErrorOf("[{translate: [1, 0, 0]}, {scale: [1, 0, 1]}]"),
                 Contains("scene.yaml:1:37: t[1].scale: a scale of zero is singular"));
    REQUIRE_THAT(transformErrorOf("[{matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]}]"),
                 Contains("scene.yaml:1:14: t[0].matrix: the transform is singular"));
    REQUIRE_THAT(transformErrorOf("[{matrix: [1, 0, 0]}]"), Contains("t[0].matrix: a matrix has 16 numbers"));
    REQUIRE_THAT(transformErrorOf("[{rotate: {axis: [0, 0, 0], angle: 10}}]"), Contains("t[0].rotate: the rotation axis is zero"));
    REQUIRE_THAT(transformErrorOf("[{rotate: {axis: [0, 0, 1], angel: 10}}]"), Contains("t[0].rotate"));
    REQUIRE_THAT(transformErrorOf("[{translate: [1, 0, 0], scale: 2}]"), Contains("t[0]: each transform operation is a mapping with one key"));
    // and inside a scene, with the shape's path
    std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: cube, transform: [{rotate: {axis: [0, 1, 0], angle: 5}}, {scale: 0}]}"}));
    REQUIRE_THAT(e, Contains("scene.yaml:3:77: shapes[0].transform[1].scale: a scale of zero is singular"));
}

// ---------------------------------------------------------------------------
// 3. Shapes

TEST_CASE("the Cornell box walls face into the box", "[scene][shapes]") {
    auto scene = load(kCornellBox);
    REQUIRE(scene->shapes.size() == 8);
    REQUIRE(scene->lights.size() == 1);
    struct Case { Vec3 o, d; const char* name; Vec3 ng; float t; };
    const Case cases[] = {
        {{0, 0.5f, 0}, {-1, 0, 0}, "red", {1, 0, 0}, 1},
        {{0, 0.5f, 0}, {1, 0, 0}, "green", {-1, 0, 0}, 1},
        {{-0.6f, 0.5f, 0.7f}, {0, -1, 0}, "floor", {0, 1, 0}, 1.5f},  // clear of the boxes
        {{0.6f, 0, 0}, {0, 1, 0}, "ceiling", {0, -1, 0}, 1},
        {{0, 0.5f, 0}, {0, 0, -1}, "back", {0, 0, 1}, 1},  // above the large box
        {{0, 0, 0}, {0, 1, 0}, "light", {0, -1, 0}, 0.99f},
        {{0.335f, 0.5f, 0.38f}, {0, -1, 0}, "small-box", {0, 1, 0}, 0.9f},
        {{-0.33f, 0.5f, -0.28f}, {0, -1, 0}, "large-box", {0, 1, 0}, 0.29f},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        SurfaceHit hit = hitOf(*scene, c.o, c.d);
        REQUIRE(hit.shape->name == c.name);
        requireNear(hit.ng, c.ng, 1e-6);
        REQUIRE(hit.t == Approx(c.t).epsilon(1e-5));
        // the shading normal agrees and the viewer is on the front
        requireNear(hit.ns, c.ng, 1e-6);
        REQUIRE(hit.onFront(-c.d));
    }
    // the light: 0.46 x 0.38, emitting, its sampled normals point down
    const Shape& light = scene->shapes[5];
    REQUIRE(light.isEmitter());
    REQUIRE(light.light != nullptr);
    REQUIRE(light.area() == Approx(4 * 0.23 * 0.19).epsilon(1e-5));
    Bounds3 b = light.bounds();
    requireNear(b.lower, {-0.23f, 0.99f, 0.01f - 0.19f}, 1e-6);
    requireNear(b.upper, {0.23f, 0.99f, 0.01f + 0.19f}, 1e-6);
    SurfacePoint sp = light.sampleArea({0.3f, 0.6f}, 0.7f);
    requireNear(sp.n, {0, -1, 0}, 1e-6);
    // the walls are 2 x 2, the boxes' areas follow from their scales
    REQUIRE(scene->shapes[0].area() == Approx(4).epsilon(1e-6));
    REQUIRE(scene->shapes[6].area() == Approx(6 * 4 * 0.09).epsilon(1e-5));
    REQUIRE(scene->shapes[7].area() == Approx(8 * (0.3 * 0.61 * 2 + 0.3 * 0.3)).epsilon(1e-5));
}

TEST_CASE("a cube's faces have outward normals", "[scene][shapes]") {
    auto scene = loadShapes({"  - {type: cube}"});
    const TriangleMesh& m = meshOf(scene->shapes[0]);
    REQUIRE(m.triangleCount() == 12);
    REQUIRE(scene->shapes[0].area() == Approx(24).epsilon(1e-6));
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (Vec3 a : axes) {
        // from outside, towards the centre, slightly off the face's diagonal
        Vec3 off = Vec3(0.1f, 0.2f, 0.3f) - a * dot(a, Vec3(0.1f, 0.2f, 0.3f));
        SurfaceHit outside = hitOf(*scene, a * 3 + off, -a);
        requireNear(outside.ng, a, 1e-6);
        REQUIRE(outside.t == Approx(2).epsilon(1e-6));
        // from inside, outwards: the same face, the same outward normal
        SurfaceHit inside = hitOf(*scene, off, a);
        requireNear(inside.ng, a, 1e-6);
        REQUIRE(inside.t == Approx(1).epsilon(1e-6));
    }
    // every triangle's winding normal points away from the centre
    for (size_t i = 0; i < m.triangleCount(); ++i) {
        Vec3 c = (m.positions[m.indices[3 * i]] + m.positions[m.indices[3 * i + 1]] + m.positions[m.indices[3 * i + 2]]) / 3;
        REQUIRE(dot(triangleNormal(m, i), c) > 0);
    }
}

TEST_CASE("rectangle and disk areas after scaling", "[scene][shapes]") {
    auto scene = loadShapes({
        "  - {type: rectangle}",
        "  - {type: rectangle, transform: [{translate: [0, 0, -5]}, {rotate: {axis: [1, 1, 0], angle: 33}}, {scale: [0.5, 3, 7]}]}",
        "  - {type: disk, transform: [{translate: [0, 0, 5]}]}",
        "  - {type: disk, transform: [{translate: [0, 0, 9]}, {scale: [2, 3, 1]}]}",
    });
    REQUIRE(scene->shapes[0].area() == Approx(4).epsilon(1e-6));
    REQUIRE(scene->shapes[1].area() == Approx(4 * 0.5 * 3).epsilon(1e-5));
    // the disk is a 256-gon inscribed in the unit circle: pi to 1e-4 relative
    REQUIRE(scene->shapes[2].area() == Approx(M_PI).epsilon(2e-4));
    REQUIRE(scene->shapes[3].area() == Approx(6 * M_PI).epsilon(2e-4));
    // rectangle: front +z, [-1,1]^2
    SurfaceHit h = hitOf(*scene, {0.99f, -0.99f, 1}, {0, 0, -1});
    REQUIRE(h.shape == &scene->shapes[0]);
    requireNear(h.ng, {0, 0, 1}, 1e-6);
    REQUIRE(!scene->geometry->intersect(Ray{{1.01f, 0, 1}, {0, 0, -1}, 1.5f}));
    // disk: front +z, unit radius
    SurfaceHit d = hitOf(*scene, {0, 0.99f, 6}, {0, 0, -1});
    REQUIRE(d.shape == &scene->shapes[2]);
    requireNear(d.ng, {0, 0, 1}, 1e-6);
    REQUIRE(d.t == Approx(1).epsilon(1e-6));
    REQUIRE(!scene->geometry->intersect(Ray{{0.72f, 0.72f, 6}, {0, 0, -1}, 1.5f}));  // radius 1.018
    REQUIRE(scene->geometry->intersect(Ray{{0.70f, 0.70f, 6}, {0, 0, -1}, 1.5f}));   // radius 0.990
}

TEST_CASE("sphere intersections are exact", "[scene][shapes][sphere]") {
    const Vec3 c{0.3f, -0.2f, 0.1f};
    const float r = 0.35f;
    auto scene = loadShapes({"  - {type: sphere, center: [0.3, -0.2, 0.1], radius: 0.35}"});
    REQUIRE(std::holds_alternative<Sphere>(scene->shapes[0].geometry));
    REQUIRE(scene->shapes[0].area() == Approx(4 * M_PI * 0.35 * 0.35).epsilon(1e-6));
    const Vec3 dirs[] = {{1, 0, 0}, {0, -1, 0}, {0.3f, 0.4f, -0.5f}, {-0.8f, 0.1f, 0.2f}, {0.01f, 0.02f, 1}};
    for (Vec3 dir : dirs) {
        Vec3 w = normalize(dir);
        Vec3 side = normalize(cross(w, Vec3(0.2f, 0.7f, 0.1f)));
        for (float offset : {0.0f, 0.2f, 0.34f}) {
            // from outside, a ray aimed past the centre by `offset`
            Vec3 o = c - w * 5 + side * offset;
            SurfaceHit h = hitOf(*scene, o, w);
            double dx = double(h.p.x) - c.x, dy = double(h.p.y) - c.y, dz = double(h.p.z) - c.z;
            double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
            INFO("direction " << str(w) << " offset " << offset);
            REQUIRE(std::abs(dist - r) <= 1e-6 * r);
            requireNear(h.ng, (h.p - c) / r, 1e-5);  // outward
            REQUIRE(dot(h.ng, w) < 0);
            double expectedT = 5 - std::sqrt(double(r) * r - double(offset) * offset);
            REQUIRE(h.t == Approx(expectedT).epsilon(1e-5));
        }
        // from the centre, outwards: the front normal still points outward
        SurfaceHit in = hitOf(*scene, c, w);
        REQUIRE(in.t == Approx(r).epsilon(1e-5));
        requireNear(in.ng, w, 1e-5);
    }
}

TEST_CASE("a sphere takes rotations, translations and uniform scales", "[scene][shapes][sphere]") {
    auto scene = loadShapes({
        "  - {type: sphere, center: [1, 0, 0], radius: 0.5, transform: [{translate: [1, 2, 3]}, "
        "{rotate: {axis: [0, 0, 1], angle: 90}}, {scale: 2}]}",
        "  - {type: sphere, transform: [{translate: [0, 0, -4]}]}",
    });
    const Sphere& s = std::get<Sphere>(scene->shapes[0].geometry);
    requireNear(s.center, {1, 4, 3}, 1e-5);  // (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,4,3)
    REQUIRE(s.radius == Approx(1).epsilon(1e-6));
    const Sphere& t = std::get<Sphere>(scene->shapes[1].geometry);
    requireNear(t.center, {0, 0, -4}, 0);
    REQUIRE(t.radius == 1);
}

TEST_CASE("OBJ meshes: fan-split polygons, counter-clockwise fronts", "[scene][shapes][obj]") {
    TempDir dir;
    // the unit quad in z = 0, counter-clockwise seen from +z, as one polygon
    dir.write("meshes/quad.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3 4\n");
    // the same clockwise (front -z)
    dir.write("meshes/quad-cw.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 4 3 2 1\n");
    // with vertex normals that point the other way: they shade, they do not decide the front
    dir.write("meshes/quad-vn.obj",
              "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 -1\nf 1//1 2//1 3//1 4//1\n");
    // a convex pentagon and a hexagon, counter-clockwise from +z: 3 and 4 triangles
    dir.write("pentagon.obj",
              "v 1 0 0\nv 0.309017 0.951057 0\nv -0.809017 0.587785 0\nv -0.809017 -0.587785 0\nv 0.309017 -0.951057 0\n"
              "f 1 2 3 4 5\n");
    dir.write("hexagon.obj",
              "v 1 0 0\nv 0.5 0.866025 0\nv -0.5 0.866025 0\nv -1 0 0\nv -0.5 -0.866025 0\nv 0.5 -0.866025 0\n"
              "f 1 2 3 4 5 6\n");
    // two triangles with negative (relative) indices, and a group
    dir.write("tris.obj", "g a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\ng b\nv 0 0 1\nv 0 1 1\nv 1 0 1\nf -3 -2 -1\n");

    auto scene = loadShapes({
        "  - {type: obj, file: meshes/quad.obj}",
        "  - {type: obj, file: meshes/quad-cw.obj, transform: [{translate: [0, 0, -3]}]}",
        "  - {type: obj, file: meshes/quad-vn.obj, transform: [{translate: [0, 0, -6]}]}",
        "  - {type: obj, file: pentagon.obj, transform: [{translate: [10, 0, 0]}]}",
        "  - {type: obj, file: hexagon.obj, transform: [{translate: [20, 0, 0]}, {scale: 2}]}",
        "  - {type: obj, file: tris.obj, transform: [{translate: [30, 0, 0]}]}",
    }, dir.file("scene.yaml"));
    REQUIRE(scene->shapes.size() == 6);

    const TriangleMesh& quad = meshOf(scene->shapes[0]);
    REQUIRE(quad.triangleCount() == 2);
    REQUIRE(quad.normals.empty());
    REQUIRE(scene->shapes[0].area() == Approx(4).epsilon(1e-6));
    for (size_t i = 0; i < 2; ++i) requireNear(triangleNormal(quad, i), {0, 0, 1}, 1e-6);
    SurfaceHit h = hitOf(*scene, {0.5f, 0.25f, 1}, {0, 0, -1});
    REQUIRE(h.shape == &scene->shapes[0]);
    requireNear(h.ng, {0, 0, 1}, 1e-6);
    requireNear(h.p, {0.5f, 0.25f, 0}, 1e-6);

    const TriangleMesh& cw = meshOf(scene->shapes[1]);
    REQUIRE(cw.triangleCount() == 2);
    for (size_t i = 0; i < 2; ++i) requireNear(triangleNormal(cw, i), {0, 0, -1}, 1e-6);

    const TriangleMesh& vn = meshOf(scene->shapes[2]);
    REQUIRE(vn.triangleCount() == 2);
    REQUIRE(vn.normals.size() == vn.positions.size());
    for (size_t i = 0; i < 2; ++i) requireNear(triangleNormal(vn, i), {0, 0, 1}, 1e-6);
    SurfaceHit hv = hitOf(*scene, {-0.5f, 0.25f, -7}, {0, 0, 1});  // from the back
    REQUIRE(hv.shape == &scene->shapes[2]);
    requireNear(hv.ng, {0, 0, 1}, 1e-6);  // the winding's front
    requireNear(hv.ns, {0, 0, 1}, 1e-6);  // the vertex normal, turned to the front
    REQUIRE(!hv.onFront({0, 0, -1}));  // the ray came from -z: wo = (0,0,-1) is on the back
    REQUIRE(hv.onFront({0, 0, 1}));

    const TriangleMesh& pent = meshOf(scene->shapes[3]);
    REQUIRE(pent.triangleCount() == 3);
    for (size_t i = 0; i < 3; ++i) requireNear(triangleNormal(pent, i), {0, 0, 1}, 1e-6);
    REQUIRE(scene->shapes[3].area() == Approx(2.5 * std::sin(2 * M_PI / 5)).epsilon(1e-5));

    const TriangleMesh& hex = meshOf(scene->shapes[4]);
    REQUIRE(hex.triangleCount() == 4);
    for (size_t i = 0; i < 4; ++i) requireNear(triangleNormal(hex, i), {0, 0, 1}, 1e-6);
    REQUIRE(scene->shapes[4].area() == Approx(4 * 1.5 * std::sqrt(3.0)).epsilon(1e-5));

    const TriangleMesh& tris = meshOf(scene->shapes[5]);
    REQUIRE(tris.triangleCount() == 2);
    requireNear(triangleNormal(tris, 0), {0, 0, 1}, 1e-6);
    requireNear(triangleNormal(tris, 1), {0, 0, -1}, 1e-6);
}

TEST_CASE("OBJ vertex normals shade smoothly and follow the transform", "[scene][shapes][obj]") {
    TempDir dir;
    // a quad whose vertex normals lean outwards, like a patch of a sphere
    dir.write("patch.obj",
              "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
              "vn -0.5 -0.5 1\nvn 0.5 -0.5 1\nvn 0.5 0.5 1\nvn -0.5 0.5 1\n"
              "f 1//1 2//2 3//3 4//4\n");
    auto scene = loadShapes({"  - {type: obj, file: patch.obj, transform: [{rotate: {axis: [1, 0, 0], angle: -90}}]}"},
                            dir.file("scene.yaml"));
    const TriangleMesh& m = meshOf(scene->shapes[0]);
    REQUIRE(m.normals.size() == m.positions.size());
    for (size_t i = 0; i < m.triangleCount(); ++i) requireNear(triangleNormal(m, i), {0, 1, 0}, 1e-6);  // +z -> +y
    SurfaceHit centre = hitOf(*scene, {0, 1, 0}, {0, -1, 0});
    requireNear(centre.ng, {0, 1, 0}, 1e-6);
    requireNear(centre.ns, {0, 1, 0}, 1e-5);
    SurfaceHit corner = hitOf(*scene, {0.99f, 1, -0.99f}, {0, -1, 0});  // near vertex (1, 1, 0) -> (1, 0, -1)
    requireNear(corner.ns, normalize(Vec3(0.5f, 1, -0.5f)), 2e-2);
}

TEST_CASE("a mirroring transform keeps the front where the transformed normal points", "[scene][shapes]") {
    TempDir dir;
    dir.write("quad.obj", "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n");
    auto scene = loadShapes({
        "  - {type: rectangle, transform: [{scale: [1, 1, -1]}]}",                                  // front -z
        "  - {type: rectangle, transform: [{translate: [0, 0, 5]}, {scale: [-1, 1, 1]}]}",          // front +z
        "  - {type: cube, transform: [{translate: [10, 0, 0]}, {scale: [-1, 1, 1]}]}",              // outward
        "  - {type: obj, file: quad.obj, transform: [{translate: [0, 0, 10]}, {scale: [1, 1, -1]}]}",  // front -z
        "  - {type: disk, transform: [{translate: [0, 0, 15]}, {rotate: {axis: [1, 0, 0], angle: 180}}, {scale: [1, 1, -1]}]}",  // +z
    }, dir.file("scene.yaml"));
    // 0: hit from above and below, ng is -z either way
    requireNear(hitOf(*scene, {0.2f, 0.3f, -1}, {0, 0, 1}).ng, {0, 0, -1}, 1e-6);
    requireNear(hitOf(*scene, {0.2f, 0.3f, 1}, {0, 0, -1}).ng, {0, 0, -1}, 1e-6);
    for (size_t i = 0; i < 2; ++i) requireNear(triangleNormal(meshOf(scene->shapes[0]), i), {0, 0, -1}, 1e-6);
    // 1: mirrored within its plane, the front stays +z
    requireNear(hitOf(*scene, {0.2f, 0.3f, 6}, {0, 0, -1}).ng, {0, 0, 1}, 1e-6);
    // 2: a mirrored cube is still outward-facing
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (Vec3 a : axes) {
        SurfaceHit h = hitOf(*scene, Vec3(10, 0.1f, 0.2f) - a * dot(a, Vec3(0, 0.1f, 0.2f)), a);
        REQUIRE(h.shape == &scene->shapes[2]);
        requireNear(h.ng, a, 1e-6);
    }
    // 3: the OBJ's front, and its vertex normals, follow the transformed normal -z
    SurfaceHit o = hitOf(*scene, {0.1f, 0.2f, 12}, {0, 0, -1});
    REQUIRE(o.shape == &scene->shapes[3]);
    requireNear(o.ng, {0, 0, -1}, 1e-6);
    requireNear(o.ns, {0, 0, -1}, 1e-6);
    REQUIRE(scene->shapes[3].area() == Approx(4).epsilon(1e-6));
    // 4: rotate 180 about x turns +z to -z, the mirror in z turns it back
    SurfaceHit d = hitOf(*scene, {0.1f, 0.2f, 16}, {0, 0, -1});
    REQUIRE(d.shape == &scene->shapes[4]);
    requireNear(d.ng, {0, 0, 1}, 1e-6);
}

// ---------------------------------------------------------------------------
// 4. Camera

TEST_CASE("the Cornell box camera looks down -z with the red wall on the left", "[scene][camera]") {
    auto scene = load(kCornellBox);
    const Camera& cam = scene->camera;
    const double tanHalf = std::tan(39.3077 / 2 * M_PI / 180);
    requireNear(cam.position(), {0, 0, 3.9f}, 0);

    Ray centre = cam.generateRay(128, 128);
    requireNear(centre.o, {0, 0, 3.9f}, 0);
    requireNear(centre.d, {0, 0, -1}, 1e-7);

    Ray left = cam.generateRay(0, 128);
    REQUIRE(left.d.x < 0);
    REQUIRE(std::abs(left.d.y) < 1e-7);
    REQUIRE(-left.d.x / -left.d.z == Approx(tanHalf).epsilon(1e-5));
    REQUIRE(cam.generateRay(256, 128).d.x / -cam.generateRay(256, 128).d.z == Approx(tanHalf).epsilon(1e-5));

    Ray top = cam.generateRay(128, 0);
    REQUIRE(top.d.y > 0);
    REQUIRE(std::abs(top.d.x) < 1e-7);
    REQUIRE(top.d.y / -top.d.z == Approx(tanHalf).epsilon(1e-5));

    Ray topLeft = cam.generateRay(0.5f, 0.5f);
    REQUIRE(topLeft.d.x < 0);
    REQUIRE(topLeft.d.y > 0);
    REQUIRE(length(topLeft.d) == Approx(1).epsilon(1e-6));
    REQUIRE(cam.pixelAngle() == Approx(2 * tanHalf / 256).epsilon(1e-5));

    // and through the scene: left column the red wall, right the green, top the ceiling, bottom the floor
    auto nameAt = [&](float x, float y) {
        auto hit = scene->geometry->intersect(cam.generateRay(x, y));
        REQUIRE(hit.has_value());
        return hit->shape->name;
    };
    REQUIRE(nameAt(10.5f, 128.5f) == "red");
    REQUIRE(nameAt(245.5f, 128.5f) == "green");
    REQUIRE(nameAt(128.5f, 10.5f) == "ceiling");
    REQUIRE(nameAt(128.5f, 245.5f) == "floor");
    REQUIRE(nameAt(128.5f, 128.5f) == "large-box");
}

TEST_CASE("fov_axis x, y, smaller and larger on a non-square film", "[scene][camera]") {
    const Transform toWorld = Transform::lookAt({0, 0, 0}, {0, 0, -1}, {0, 1, 0});
    const double t = std::tan(30 * M_PI / 180);  // fov 60
    // half-angle tangents along x (left edge, middle row) and y (top edge, middle column)
    auto tangents = [](const Camera& cam, int w, int h) {
        Ray rx = cam.generateRay(0, h / 2.0f), ry = cam.generateRay(w / 2.0f, 0);
        REQUIRE(rx.d.x < 0);
        REQUIRE(ry.d.y > 0);
        return std::pair<double, double>(-rx.d.x / -rx.d.z, ry.d.y / -ry.d.z);
    };
    struct Case { const char* axis; int w, h; double tx, ty; };
    const Case cases[] = {
        {"x", 200, 100, t, t / 2},       {"y", 200, 100, 2 * t, t},       {"smaller", 200, 100, 2 * t, t},
        {"larger", 200, 100, t, t / 2},  {"x", 100, 200, t, 2 * t},       {"y", 100, 200, t / 2, t},
        {"smaller", 100, 200, t, 2 * t}, {"larger", 100, 200, t / 2, t},  {"smaller", 64, 64, t, t},
    };
    for (const Case& c : cases) {
        INFO("fov_axis " << c.axis << " film " << c.w << " x " << c.h);
        // through the loader
        std::string text = "camera: {fov: 60, fov_axis: " + std::string(c.axis) +
                           ", look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0]}}\n"
                           "film: {width: " + std::to_string(c.w) + ", height: " + std::to_string(c.h) + "}\n"
                           "shapes:\n  - {type: rectangle, transform: [{translate: [0, 0, -5]}]}\n";
        auto scene = load(text);
        REQUIRE(scene->film.width == c.w);
        REQUIRE(scene->film.height == c.h);
        auto [tx, ty] = tangents(scene->camera, c.w, c.h);
        REQUIRE(tx == Approx(c.tx).epsilon(1e-5));
        REQUIRE(ty == Approx(c.ty).epsilon(1e-5));
        // and directly
        auto [dx, dy] = tangents(Camera(toWorld, 60, c.axis[0], c.w, c.h), c.w, c.h);  // 'x', 'y', 's', 'l'
        REQUIRE(dx == Approx(c.tx).epsilon(1e-5));
        REQUIRE(dy == Approx(c.ty).epsilon(1e-5));
    }
    // the default fov_axis is x
    auto scene = load("camera: {fov: 60, look_at: {origin: [0, 0, 0], target: [0, 0, -1]}}\n"
                      "film: {width: 100, height: 200}\nshapes:\n  - {type: rectangle}\n");
    auto [tx, ty] = tangents(scene->camera, 100, 200);
    REQUIRE(tx == Approx(t).epsilon(1e-5));
    REQUIRE(ty == Approx(2 * t).epsilon(1e-5));
}

TEST_CASE("the camera's right is forward x up, also for other orientations", "[scene][camera]") {
    // looking along +x with up +z: the right is +x cross +z = -y
    auto scene = load("camera: {look_at: {origin: [0, 0, 0], target: [5, 0, 0], up: [0, 0, 1]}}\n"
                      "shapes:\n  - {type: rectangle}\n");
    Ray centre = scene->camera.generateRay(128, 128);
    requireNear(centre.d, {1, 0, 0}, 1e-7);
    REQUIRE(scene->camera.generateRay(256, 128).d.y < 0);  // right edge
    REQUIRE(scene->camera.generateRay(128, 0).d.z > 0);    // top edge
    // up not perpendicular to the view: projected
    auto tilted = load("camera: {look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 1]}}\n"
                       "shapes:\n  - {type: rectangle}\n");
    requireNear(tilted->camera.generateRay(128, 128).d, {0, 0, -1}, 1e-7);
    Ray top = tilted->camera.generateRay(128, 0);
    REQUIRE(top.d.y > 0);
    REQUIRE(std::abs(top.d.x) < 1e-7);
}

TEST_CASE("camera errors", "[scene][camera][errors]") {
    REQUIRE_THAT(errorOf(lines({"camera: {fov_axis: diagonal, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
                                "shapes:", "  - {type: rectangle}"})),
                 Contains("scene.yaml:1:20: camera.fov_axis: must be x, y, smaller or larger, got 'diagonal'"));
    REQUIRE_THAT(errorOf(lines({"camera: {fov: 180, look_at: {origin: [0, 0, 3.9], target: [0, 0, 0]}}",
                                "shapes:", "  - {type: rectangle}"})),
                 Contains("scene.yaml:1:15: camera.fov: must lie in"));
    REQUIRE_THAT(errorOf(lines({"camera: {look_at: {origin: [1, 2, 3], target: [1, 2, 3]}}",
                                "shapes:", "  - {type: rectangle}"})),
                 Contains("scene.yaml:1:19: camera.look_at: look_at origin and target coincide"));
    REQUIRE_THAT(errorOf(lines({"camera: {look_at: {origin: [0, 0, 3], target: [0, 0, 0], up: [0, 0, 1]}}",
                                "shapes:", "  - {type: rectangle}"})),
                 Contains("scene.yaml:1:19: camera.look_at: look_at up is parallel to the view direction"));
}

// ---------------------------------------------------------------------------
// 5. Render settings

TEST_CASE("render: keys are read", "[scene][settings]") {
    SECTION("defaults when absent") {
        auto scene = load(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle}"}));
        const RenderSettings& s = RenderSettings::ofScene(*scene);
        REQUIRE(s.spbpm.method == ParallelMethod::SemiSync);
        REQUIRE(s.threads == 0);
        REQUIRE(!s.accuracy.has_value());
        REQUIRE(s.timeLimit == 600);
        REQUIRE(s.maxDepth == 64);
        REQUIRE(s.seed == 1);
    }
    SECTION("every key of the spec") {
        auto scene = load(lines({
            kCamera.c_str(),
            "shapes:",
            "  - {type: rectangle}",
            "render:",
            "  method: async",
            "  threads: 3",
            "  accuracy: 0.05",
            "  time_limit: 12.5",
            "  max_depth: 7",
            "  seed: 4294967297",
        }));
        const RenderSettings& s = RenderSettings::ofScene(*scene);
        REQUIRE(s.spbpm.method == ParallelMethod::Async);
        REQUIRE(s.threads == 3);
        REQUIRE(s.accuracy.has_value());
        REQUIRE(*s.accuracy == 0.05);
        REQUIRE(s.timeLimit == 12.5);
        REQUIRE(s.maxDepth == 7);
        REQUIRE(s.seed == 4294967297ull);
    }
    SECTION("each method") {
        for (const char* m : {"sync", "async", "semisync"}) {
            auto scene = load(kCamera + "\nshapes:\n  - {type: rectangle}\nrender: {method: " + m + "}\n");
            REQUIRE(kParallelMethodNames.name(RenderSettings::ofScene(*scene).spbpm.method) == m);
        }
    }
}

TEST_CASE("invalid render: values are rejected with the key named", "[scene][settings][errors]") {
    struct Case { const char* line; const char* expected; };
    // "render: {" is 9 characters: the value of the first key starts at column 10 + len(key) + 2
    const Case cases[] = {
        {"render: {method: fast}", "scene.yaml:4:18: render.method: must be sync, async or semisync, got 'fast'"},
        {"render: {threads: -1}", "scene.yaml:4:19: render.threads: must lie in [0, 4096], got -1"},
        {"render: {threads: 2.5}", "scene.yaml:4:19: render.threads: expected a whole number"},
        {"render: {threads: many}", "scene.yaml:4:19: render.threads: expected a number, got 'many'"},
        {"render: {accuracy: 0}", "scene.yaml:4:20: render.accuracy: must lie in"},
        {"render: {accuracy: -0.1}", "scene.yaml:4:20: render.accuracy: must lie in"},
        {"render: {time_limit: -5}", "scene.yaml:4:22: render.time_limit: must lie in"},
        {"render: {max_depth: 0}", "scene.yaml:4:21: render.max_depth: must lie in"},
        {"render: {max_depth: 3.5}", "scene.yaml:4:21: render.max_depth: expected a whole number"},
        {"render: {seed: -1}", "scene.yaml:4:16: render.seed: must lie in"},
        {"render: {seed: 1.5}", "scene.yaml:4:16: render.seed: expected a whole number"},
        {"render: {seed: [1]}", "scene.yaml:4:16: render.seed: expected a number"},
        {"render: {method: [sync]}", "scene.yaml:4:18: render.method: expected a string"},
        {"render: []", "scene.yaml:4:9: render: expected a mapping"},
    };
    for (const Case& c : cases) {
        INFO(c.line);
        std::string e = errorOf(lines({kCamera.c_str(), "shapes:", "  - {type: rectangle}", c.line}));
        REQUIRE_THAT(e, Contains(c.expected));
    }
}

// ---------------------------------------------------------------------------
// The project's own scenes

TEST_CASE("the project's scene files load", "[scene][files]") {
    SECTION("cornell-box") {
        auto scene = Scene::load(std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-box/scene.yaml");
        REQUIRE(scene->shapes.size() == 8);
        REQUIRE(scene->lights.size() == 1);
        REQUIRE(scene->materials.size() == 3 + 1);  // and the fallback
        REQUIRE(scene->film.width == 256);
        REQUIRE(scene->film.height == 256);
        REQUIRE(RenderSettings::ofScene(*scene).maxDepth == 64);
        requireNear(scene->camera.generateRay(128, 128).d, {0, 0, -1}, 1e-7);
        auto hit = scene->geometry->intersect(scene->camera.generateRay(10.5f, 128.5f));
        REQUIRE(hit.has_value());
        REQUIRE(hit->shape->name == "red-wall");
        requireNear(hit->ng, {1, 0, 0}, 1e-6);
    }
    SECTION("cornell-caustics") {
        auto scene = Scene::load(std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-caustics/scene.yaml");
        REQUIRE(scene->shapes.size() == 8);
        REQUIRE(scene->lights.size() == 1);
        int spheres = 0;
        for (const Shape& s : scene->shapes) spheres += std::holds_alternative<Sphere>(s.geometry);
        REQUIRE(spheres == 2);
        // both spheres rest on the floor
        for (const Shape& s : scene->shapes)
            if (auto* sp = std::get_if<Sphere>(&s.geometry)) REQUIRE(sp->center.y - sp->radius == Approx(-1).margin(1e-6));
    }
}
