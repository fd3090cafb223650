// The shape registry: each `type:` builds its world-space geometry from its keys.
#include <tiny_obj_loader.h>
#include <cmath>
#include "core/registry.h"
#include "core/transform.h"
#include "geometry/shape.h"
#include "core/scene_node.h"

namespace spbpm {
namespace {

/// Applies the transform; a mirroring transform would flip the winding, so the
/// triangles are re-wound to keep the front where the transformed normal points.
TriangleMesh transformed(TriangleMesh mesh, const Transform& m) {
    for (Vec3& p : mesh.positions) p = m.point(p);
    for (Vec3& n : mesh.normals) n = normalize(m.normal(n));
    if (m.determinant3() < 0)
        for (size_t i = 0; i < mesh.indices.size(); i += 3) std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
    return mesh;
}

/// [-1, 1]^2 in z = 0, front +z.
TriangleMesh unitRectangle() {
    return {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {}, {0, 1, 2, 0, 2, 3}};
}

// Keys of the `rectangle` shape:
// | key       | default  | range | meaning                   |
// |-----------|----------|-------|---------------------------|
// | transform | identity |       | places [-1, 1]^2 in z = 0 |
void rectangle(const SceneNode& node, Shape& shape) {
    shape.geometry = transformed(unitRectangle(), node.getTransform("transform"));
}

/// [-1, 1]^3 with outward fronts: six faces, each the unit rectangle turned outward.
// Keys of the `cube` shape:
// | key       | default  | range | meaning          |
// |-----------|----------|-------|------------------|
// | transform | identity |       | places [-1, 1]^3 |
void cube(const SceneNode& node, Shape& shape) {
    const Transform faces[6] = {
        Transform::translate({0, 0, 1}),
        Transform::translate({0, 0, -1}) * Transform::rotate({0, 1, 0}, 180),
        Transform::translate({1, 0, 0}) * Transform::rotate({0, 1, 0}, 90),
        Transform::translate({-1, 0, 0}) * Transform::rotate({0, 1, 0}, -90),
        Transform::translate({0, 1, 0}) * Transform::rotate({1, 0, 0}, -90),
        Transform::translate({0, -1, 0}) * Transform::rotate({1, 0, 0}, 90),
    };
    TriangleMesh mesh;
    for (const Transform& f : faces) {
        TriangleMesh face = transformed(unitRectangle(), f);
        auto base = uint32_t(mesh.positions.size());
        for (Vec3 p : face.positions) mesh.positions.push_back({std::round(p.x), std::round(p.y), std::round(p.z)});
        for (uint32_t i : face.indices) mesh.indices.push_back(base + i);
    }
    shape.geometry = transformed(std::move(mesh), node.getTransform("transform"));
}

/// The unit disk in z = 0, front +z, as a fan of 256 triangles: its area is pi to
/// within 1e-4 (relative), well below any render's noise.
// Keys of the `disk` shape:
// | key       | default  | range | meaning                       |
// |-----------|----------|-------|-------------------------------|
// | transform | identity |       | places the unit disk in z = 0 |
void disk(const SceneNode& node, Shape& shape) {
    constexpr int kSegments = 256;
    TriangleMesh mesh;
    mesh.positions.push_back({0, 0, 0});
    for (int i = 0; i < kSegments; ++i) {
        double phi = 2 * M_PI * i / kSegments;
        mesh.positions.push_back({float(std::cos(phi)), float(std::sin(phi)), 0});
        mesh.indices.insert(mesh.indices.end(), {0, uint32_t(1 + i), uint32_t(1 + (i + 1) % kSegments)});
    }
    shape.geometry = transformed(std::move(mesh), node.getTransform("transform"));
}

// Keys of the `sphere` shape:
// | key       | default   | range             | meaning                                        |
// |-----------|-----------|-------------------|------------------------------------------------|
// | center    | [0, 0, 0] |                   | the centre                                     |
// | radius    | 1         | (0, inf)          | the radius                                     |
// | transform | identity  | similarities only | extension: moves the centre, scales the radius |
void sphere(const SceneNode& node, Shape& shape) {
    Sphere s{node.getVec3("center", {0, 0, 0}), float(node.getNumberIn("radius", 1.0, 0, INFINITY))};
    if (s.radius <= 0) node.failAt("radius", "must be positive");
    if (node.has("transform")) {
        Transform m = node.getTransform("transform");
        Vec3 axes[3] = {m.vector({1, 0, 0}), m.vector({0, 1, 0}), m.vector({0, 0, 1})};
        float scale = length(axes[0]);
        // equal lengths and pairwise orthogonal: a similarity (a mirror is fine too)
        for (int i = 0; i < 3; ++i)
            if (std::abs(length(axes[i]) - scale) > 1e-5f * scale ||
                std::abs(dot(axes[i], axes[(i + 1) % 3])) > 1e-5f * scale * scale)
                node.failAt("transform", "a sphere takes only rotations, translations and uniform scales");
        s.center = m.point(s.center);
        s.radius *= scale;
    }
    shape.geometry = s;
}

/// Triangles and polygons (fan-split); vertex normals where the file has them.
// Keys of the `obj` shape:
// | key          | default  | range       | meaning                                          |
// |--------------|----------|-------------|--------------------------------------------------|
// | file         | required |             | the Wavefront OBJ file                           |
// | transform    | identity |             | places the mesh                                  |
// | face_normals | false    | true, false | extension: shade flat, whatever normals it holds |
void obj(const SceneNode& node, Shape& shape) {
    std::string path = node.resolvePath(node.getString("file"));
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) node.failAt("file", "cannot read '" + path + "': " + reader.Error());
    const auto& attrib = reader.GetAttrib();
    TriangleMesh mesh;
    bool hasNormals = !attrib.normals.empty();
    for (const auto& s : reader.GetShapes()) {
        for (const auto& idx : s.mesh.indices) {
            if (idx.vertex_index < 0) node.failAt("file", "'" + path + "' has a face without a vertex");
            const float* v = &attrib.vertices[3 * size_t(idx.vertex_index)];
            mesh.positions.push_back({v[0], v[1], v[2]});
            if (hasNormals) {
                if (idx.normal_index < 0) {
                    hasNormals = false;  // normals on some faces only: shade flat everywhere
                } else {
                    const float* n = &attrib.normals[3 * size_t(idx.normal_index)];
                    mesh.normals.push_back({n[0], n[1], n[2]});
                }
            }
            mesh.indices.push_back(uint32_t(mesh.indices.size()));
        }
    }
    if (!hasNormals || node.getBool("face_normals", false)) mesh.normals.clear();
    if (mesh.indices.empty()) node.failAt("file", "'" + path + "' has no faces");
    for (Vec3 p : mesh.positions)
        if (!isFinite(p)) node.failAt("file", "'" + path + "' has a vertex that is not a finite number");
    shape.geometry = transformed(std::move(mesh), node.getTransform("transform"));
}

}  // namespace

ShapeFactory findShapeFactory(const std::string& type) {
    static const Registry<ShapeFactory> registry = {
        {"rectangle", &rectangle}, {"cube", &cube}, {"disk", &disk}, {"sphere", &sphere}, {"obj", &obj},
    };
    return findFactory(registry, type);
}

}  // namespace spbpm
