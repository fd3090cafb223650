// Scene::load: the scene file's top-level sections, each object built by its
// registered factory from its own description.
#include <algorithm>
#include <map>
#include "materials/diffuse.h"
#include "textures/texture.h"
#include "scene/scene.h"
#include "core/scene_node.h"

namespace spbpm {
namespace {

using MaterialTable = std::map<std::string, const Material*>;
using MediumTable = std::map<std::string, const Medium*>;

void checkTopLevelKeys(const SceneNode& root) {
    root.allowOnly({"camera", "film", "materials", "shapes", "lights", "media", "render"});
}

// Keys of the `film` block:
// | key     | default | range      | meaning                                         |
// |---------|---------|------------|-------------------------------------------------|
// | width   | 256     | [1, 65536] | pixels, a whole number                          |
// | height  | 256     | [1, 65536] | pixels, a whole number                          |
// | rfilter | box     |            | extension: the reconstruction filter, a mapping |
Film readFilm(const SceneNode& node) {
    Film film;
    film.width = node.getInt("width", film.width, 1, 65536);
    film.height = node.getInt("height", film.height, 1, 65536);
    if (auto filter = node.optionalChild("rfilter")) film.filter = PixelFilter::create(*filter);
    node.finish();
    film.filter.prepare(film.width, film.height);
    return film;
}

/// The `type:` of an object; YAML reads a bare `null` as no value, which here can
/// only mean the null material.
std::string typeOf(const SceneNode& node) {
    SceneNode type = node.child("type");
    return type.isNull() ? "null" : type.asString();
}

MaterialTable readMaterials(const SceneNode& section, std::vector<std::unique_ptr<Material>>& out) {
    MaterialTable table;
    for (const auto& [name, node] : section.entries()) {
        out.push_back(createMaterial(node));
        table[name] = out.back().get();
    }
    return table;
}

MediumTable readMedia(const SceneNode& section, std::vector<std::unique_ptr<Medium>>& out) {
    MediumTable table;
    for (const auto& [name, node] : section.entries()) {
        out.push_back(createMedium(name, node));
        table[name] = out.back().get();
    }
    return table;
}

/// The medium named under `key` (which must exist in the media section).
const Medium* mediumNamed(const SceneNode& node, const std::string& key, const MediumTable& media) {
    std::string name = node.getString(key);
    auto it = media.find(name);
    if (it == media.end()) node.failAt(key, "no medium is named '" + name + "'");
    return it->second;
}

void readMediumSides(const SceneNode& node, const MediumTable& media, Shape& shape) {
    if (node.has("interior")) shape.interior = mediumNamed(node, "interior", media);
    if (node.has("exterior")) shape.exterior = mediumNamed(node, "exterior", media);
    shape.isMediumBoundary = node.has("interior") || node.has("exterior");
}

// Keys of the `shape` block (common to every shape type):
// | key       | default                  | range             | meaning                                            |
// |-----------|--------------------------|-------------------|----------------------------------------------------|
// | material  | diffuse, reflectance 0.5 | a material's name | the surface; extension: may be left out            |
// | emission  | 0                        | [0, inf)          | radiance from the front side, a colour or texture; not 0: an area light |
// | two_sided | false                    | true, false       | an emitting shape emits from both sides            |
// | name      | TYPE at line N           |                   | used only in messages                              |
// | interior  | vacuum                   | a medium's name   | the medium on the back side                        |
// | exterior  | vacuum                   | a medium's name   | the medium on the front side                       |
// | flip_normals | false                 | true, false       | extension: the front is the other side (meshes)    |
Shape readShape(const SceneNode& node, const MaterialTable& materials, const MediumTable& media,
                const Material* fallback) {
    Shape shape;
    std::string type = typeOf(node);
    ShapeFactory factory = findShapeFactory(type);
    if (!factory) node.failAt("type", "unknown shape type '" + type + "' (rectangle, cube, sphere, disk, cylinder, obj, ply, serialized)");
    shape.name = node.getString("name", type + " at line " + std::to_string(node.location().line));
    shape.material = fallback;
    if (node.has("material")) {
        std::string name = node.getString("material");
        auto it = materials.find(name);
        if (it == materials.end()) node.failAt("material", "no material is named '" + name + "'");
        shape.material = it->second;
    }
    shape.isNullSurface = shape.material->isNull();
    const RgbTexture emission = readRgbTexture(node.optionalChild("emission"), Rgb(0), {0, INFINITY});
    shape.emission = emission.mean();
    shape.emissionTexture = emission.texture();
    if (shape.isEmitter() && shape.isNullSurface)
        node.failAt("emission", "a shape with the null material has no surface to emit from");
    shape.twoSided = node.getBool("two_sided", false);
    readMediumSides(node, media, shape);
    factory(node, shape);
    if (node.getBool("flip_normals", false)) {
        auto* mesh = std::get_if<TriangleMesh>(&shape.geometry);
        if (!mesh) node.failAt("flip_normals", "a sphere's front is its outside");
        mesh->flip();
    }
    node.finish();
    return shape;
}

/// An emitting medium must fill shapes (be their interior) and nothing else, so
/// that the points drawn where it emits can be told inside it or not; a
/// homogeneous one draws them in those shapes' boxes.
void placeEmittingMedia(const SceneNode& section, Scene& scene) {
    for (const auto& [name, node] : section.entries()) {
        Medium* medium = nullptr;
        for (auto& m : scene.media)
            if (m->name() == name) medium = m.get();
        if (!medium || !medium->emits()) continue;
        if (scene.cameraMedium == medium)
            node.fail("an emitting medium must fill shapes (be their interior), and this one is the camera's medium");
        std::vector<Bounds3> boxes;
        for (const Shape& shape : scene.shapes) {
            if (shape.exterior == medium)
                node.fail("an emitting medium must fill shapes (be their interior), and this one is the exterior of a shape");
            if (shape.interior == medium) boxes.push_back(shape.bounds());
        }
        if (boxes.empty()) node.fail("an emitting medium must fill shapes (be their interior), and no shape names it");
        medium->setEmitterBoxes(boxes);
    }
}

}  // namespace

std::unique_ptr<Scene> Scene::load(const std::string& path, const SceneDefines& defines) {
    return build(readSceneFile(path, defines));
}

std::unique_ptr<Scene> Scene::fromText(const std::string& text, const std::string& fileName,
                                       const SceneDefines& defines) {
    return build(parseSceneText(text, fileName, defines));
}

std::unique_ptr<Scene> Scene::build(const SceneNode& root) {
    checkTopLevelKeys(root);
    std::unique_ptr<Scene> scene(new Scene());
    if (auto film = root.optionalChild("film")) scene->film = readFilm(*film);
    MediumTable media;
    if (auto section = root.optionalChild("media")) media = readMedia(*section, scene->media);
    SceneNode camera = root.child("camera");
    if (camera.has("medium")) scene->cameraMedium = mediumNamed(camera, "medium", media);
    scene->camera = Camera::create(camera, scene->film.width, scene->film.height);
    if (auto render = root.optionalChild("render")) {
        if (!render->isMap()) render->fail("expected a mapping of render settings");
        scene->renderBlock = std::make_shared<const SceneNode>(*render);
    }

    MaterialTable materials;
    if (auto section = root.optionalChild("materials")) materials = readMaterials(*section, scene->materials);
    scene->materials.push_back(std::make_unique<Diffuse>(Rgb(0.5f)));  // for shapes that name none
    const Material* fallback = scene->materials.back().get();

    SceneNode shapes = root.child("shapes");
    for (const SceneNode& node : shapes.elements()) scene->shapes.push_back(readShape(node, materials, media, fallback));
    if (scene->shapes.empty()) shapes.fail("a scene needs at least one shape");

    if (auto section = root.optionalChild("media")) placeEmittingMedia(*section, *scene);

    if (auto section = root.optionalChild("lights")) {
        for (const SceneNode& node : section->elements()) {
            std::string type = typeOf(node);
            LightFactory factory = findLightFactory(type);
            if (!factory) node.failAt("type", "unknown light type '" + type + "' (point, spot, directional, constant, envmap)");
            scene->lights.push_back(factory(node));
        }
    }
    scene->files = root.files();
    scene->finalize();
    return scene;
}

void Scene::finalize() {
    std::vector<std::pair<const Shape*, Bounds3>> boundaries;
    for (const Shape& shape : shapes)
        if (shape.isMediumBoundary) boundaries.emplace_back(&shape, shape.bounds());
    for (Shape& shape : shapes) {
        shape.prepareSampling();
        if (!shape.isEmitter()) continue;
        auto light = std::make_unique<AreaLight>(shape);
        // within a few ray offsets: a boundary laid on the light may sit a rounding off it
        const Bounds3 bounds = shape.bounds();
        for (const auto& [boundary, extent] : boundaries)
            light->mediumVaries |= boundary != &shape && mayMeetBoundary(extent, bounds, kCoincidence * shape.offsetScale());
        shape.light = light.get();
        lights.push_back(std::move(light));
    }
    for (auto& medium : media) {
        if (!medium->emits() || medium->emitters().empty()) continue;
        auto light = std::make_unique<MediumLight>(*medium);
        mediumLights_.emplace_back(medium.get(), light.get());
        lights.push_back(std::move(light));
    }
    geometry = std::make_unique<Geometry>(shapes);
    Bounds3 b = geometry->bounds();
    sphere.center = b.center();
    sphere.radius = std::max(length(b.diagonal()) * 0.5f, 1e-6f) * 1.001f;
    std::vector<const Light*> all;
    for (auto& light : lights) {
        light->setSceneSphere(sphere);
        all.push_back(light.get());
        if (auto* env = dynamic_cast<const EnvironmentLight*>(light.get())) environments.push_back(env);
    }
    lightSampler = LightSampler(all);
    if (hasMedia())
        for (auto& light : lights) light->medium = mediumAt(light->referencePoint());
}

const Medium* Scene::mediumBeyondBoundary(const SurfaceHit& hit, Vec3 direction) const {
    constexpr int kCapacity = 8;
    BoundaryCrossing crossings[kCapacity];
    // A window of a few offsets either side of the hit, along the ray.
    Vec3 d = normalize(direction);
    float window = 4 * hit.offsetScale;
    int n = geometry->boundaryCrossings(Ray{hit.p - d * window, d}, 0, 2 * window, crossings, kCapacity);
    for (int i = 0; i < n; ++i)
        if (crossings[i].entering && crossings[i].shape != hit.shape) return crossings[i].shape->interior;
    return dot(direction, hit.ng) < 0 ? hit.shape->interior : hit.shape->exterior;
}

/// The nearest boundary along a probe ray decides: leaving a shape's interior
/// there, p is inside it. The boundaries alone are searched, so that one laid
/// on a wall is not hidden by the wall. A ray that escapes says nothing, so the
/// opposite direction is tried too.
const Medium* Scene::mediumAt(Vec3 p) const {
    constexpr int kCapacity = 64;
    BoundaryCrossing crossings[kCapacity];
    for (Vec3 d : {kOffAxisDirection, -kOffAxisDirection}) {
        int n = geometry->boundaryCrossings(Ray{p, d}, 0, INFINITY, crossings, kCapacity);
        if (n == 0) continue;
        const BoundaryCrossing& nearest =
            *std::min_element(crossings, crossings + n, [](auto& a, auto& b) { return a.t < b.t; });
        return nearest.entering ? nearest.shape->exterior : nearest.shape->interior;
    }
    return nullptr;
}

}  // namespace spbpm
