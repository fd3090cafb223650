// The shape registry: each `type:` builds its world-space geometry from its keys.
#include <cmath>
#include <cstdint>
#include <functional>
#include "core/frame.h"
#include "core/registry.h"
#include "core/transform.h"
#include "geometry/mesh_file.h"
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

/// [-1, 1]^2 in z = 0, front +z; uv = ((x + 1) / 2, (y + 1) / 2), as Mitsuba's.
TriangleMesh unitRectangle() {
    return {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {}, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {0, 1, 2, 0, 2, 3}};
}

/// A shape whose texture coordinates follow from its object space (UvMap).
void setAnalyticUv(Shape& shape, UvMap map, const Transform& objectToWorld) {
    shape.uvMap = map;
    shape.worldToObject = objectToWorld.inverse();
    shape.objectToWorld = objectToWorld;
}

// Keys of the `rectangle` shape:
// | key       | default  | range | meaning                   |
// |-----------|----------|-------|---------------------------|
// | transform | identity |       | places [-1, 1]^2 in z = 0 |
void rectangle(const SceneNode& node, Shape& shape) {
    shape.geometry = transformed(unitRectangle(), node.getTransform("transform"));
}

/// [-1, 1]^3 with outward fronts: six faces, each the unit rectangle turned
/// outward, with the texture coordinates of Mitsuba's cube: on each face, those
/// of the corner of Mitsuba's vertex table at the same place (uv is affine over a
/// face, so it is Mitsuba's everywhere). Mitsuba's own triangulation, which
/// splits the faces along the other diagonals, is not taken: with it, the
/// spbpm-mis renders of the exact fog rooms (test_exact_rooms.cpp) had 12 times
/// the standard error, a dependence on the split that is not understood yet.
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
    // Mitsuba's cube: four corners a face, uv (0, 1), (1, 1), (1, 0), (0, 0) round each
    static const float kMitsubaCorners[24][3] = {
        {1, -1, -1}, {1, -1, 1}, {-1, -1, 1}, {-1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, 1, 1}, {1, 1, 1},
        {1, -1, -1}, {1, 1, -1}, {1, 1, 1}, {1, -1, 1},     {1, -1, 1}, {1, 1, 1},   {-1, 1, 1}, {-1, -1, 1},
        {-1, -1, 1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, -1}, {1, 1, -1}, {1, -1, -1}, {-1, -1, -1}, {-1, 1, -1},
    };
    static const Vec2 kMitsubaUvs[4] = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
    auto mitsubaUv = [](Vec3 p, Vec3 normal) {
        for (int face = 0; face < 6; ++face) {
            const float* c = kMitsubaCorners[4 * face];
            const float* d = kMitsubaCorners[4 * face + 2];  // the opposite corner: the face's centre is between
            if (dot(Vec3((c[0] + d[0]) / 2, (c[1] + d[1]) / 2, (c[2] + d[2]) / 2), normal) < 0.5f) continue;
            for (int k = 0; k < 4; ++k) {
                const float* q = kMitsubaCorners[4 * face + k];
                if (p.x == q[0] && p.y == q[1] && p.z == q[2]) return kMitsubaUvs[k];
            }
        }
        return Vec2{};
    };
    TriangleMesh mesh;
    for (const Transform& f : faces) {
        TriangleMesh face = transformed(unitRectangle(), f);
        const auto base = uint32_t(mesh.positions.size());
        const Vec3 normal = f.vector({0, 0, 1});
        for (Vec3 p : face.positions) {
            const Vec3 corner{std::round(p.x), std::round(p.y), std::round(p.z)};
            mesh.positions.push_back(corner);
            mesh.uvs.push_back(mitsubaUv(corner, normal));
        }
        for (uint32_t i : face.indices) mesh.indices.push_back(base + i);
    }
    shape.geometry = transformed(std::move(mesh), node.getTransform("transform"));
}

/// The unit disk in z = 0, front +z, as a fan of 256 triangles: its area is pi to
/// within 1e-4 (relative), well below any render's noise. Its uv is polar (UvMap).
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
    const Transform toWorld = node.getTransform("transform");
    shape.geometry = transformed(std::move(mesh), toWorld);
    setAnalyticUv(shape, UvMap::Disk, toWorld);
}

/// Mitsuba's open tube from p0 to p1, outward fronts, as 512 quads round its axis
/// with radial vertex normals: its area is 2 pi r h to within 1e-5 (relative),
/// and it shades as the smooth tube. Its uv is Mitsuba's (UvMap), in the object
/// space where the tube is the unit one round z from 0 to 1.
// Keys of the `cylinder` shape:
// | key       | default   | range    | meaning                              |
// |-----------|-----------|----------|--------------------------------------|
// | p0        | [0, 0, 0] |          | the centre of one end                |
// | p1        | [0, 0, 1] | not p0   | the centre of the other end          |
// | radius    | 1         | (0, inf) | the radius                           |
// | transform | identity  |          | places the tube                      |
void cylinder(const SceneNode& node, Shape& shape) {
    constexpr int kSegments = 512;
    const Vec3 p0 = node.getVec3("p0", {0, 0, 0}), p1 = node.getVec3("p1", {0, 0, 1});
    const auto radius = float(node.getNumberIn("radius", 1.0, 0, INFINITY));
    if (!(radius > 0)) node.failAt("radius", "must be positive");
    if (!(lengthSquared(p1 - p0) > 0)) node.failAt("p1", "must differ from p0");
    const Frame frame(normalize(p1 - p0));
    TriangleMesh mesh;
    for (int i = 0; i < kSegments; ++i) {
        const double phi = 2 * M_PI * i / kSegments;
        const Vec3 radial = frame.toWorld({float(std::cos(phi)), float(std::sin(phi)), 0});
        mesh.positions.insert(mesh.positions.end(), {p0 + radial * radius, p1 + radial * radius});
        mesh.normals.insert(mesh.normals.end(), {radial, radial});
        const auto a = uint32_t(2 * i), b = uint32_t(2 * ((i + 1) % kSegments));
        // counter-clockwise seen from outside: round the axis, then along it
        mesh.indices.insert(mesh.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
    }
    const Transform toWorld = node.getTransform("transform");
    shape.geometry = transformed(std::move(mesh), toWorld);
    const Transform toFrame(Transform::Matrix{{{frame.s.x, frame.t.x, frame.n.x, 0},
                                                                   {frame.s.y, frame.t.y, frame.n.y, 0},
                                                                   {frame.s.z, frame.t.z, frame.n.z, 0},
                                                                   {0, 0, 0, 1}}});
    setAnalyticUv(shape, UvMap::Cylinder, toWorld * Transform::translate(p0) * toFrame * Transform::scale({radius, radius, length(p1 - p0)}));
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
    const Transform m = node.getTransform("transform");
    setAnalyticUv(shape, UvMap::Sphere, m * Transform::translate(s.center) * Transform::scale(Vec3(s.radius)));
    if (node.has("transform")) {
        const auto scale = m.similarityScale();
        if (!scale) node.failAt("transform", "a sphere takes only rotations, translations and uniform scales");
        s.center = m.point(s.center);
        s.radius *= *scale;
    }
    shape.geometry = s;
}

/// How a mesh file's vertex normals are taken: Mitsuba's `face_normals`, and
/// spbpm's `compute_normals` (Mitsuba computes them where a file has none).
VertexNormals vertexNormals(const SceneNode& node) {
    const bool face = node.getBool("face_normals", false), computed = node.getBool("compute_normals", false);
    if (face) return VertexNormals::Face;
    return computed ? VertexNormals::Computed : VertexNormals::File;
}

/// A mesh file's triangles (polygons fan-split from their first vertex), placed.
void meshFile(const SceneNode& node, Shape& shape, const std::function<TriangleMesh(const std::string&, VertexNormals)>& read) {
    const std::string path = node.resolvePath(node.getString("file"));
    const VertexNormals normals = vertexNormals(node);
    TriangleMesh mesh;
    try {
        mesh = read(path, normals);
    } catch (const std::runtime_error& e) {
        node.failAt("file", e.what());
    }
    shape.geometry = transformed(std::move(mesh), node.getTransform("transform"));
}

// Keys of the `obj` shape:
// | key             | default  | range       | meaning                                                   |
// |-----------------|----------|-------------|-----------------------------------------------------------|
// | file            | required |             | the Wavefront OBJ file                                    |
// | transform       | identity |             | places the mesh                                           |
// | face_normals    | false    | true, false | extension: shade flat, whatever normals it holds          |
// | compute_normals | false    | true, false | extension: where it has no normals, Mitsuba's (by angle)  |
// | flip_tex_coords | true     | true, false | turn v (up the image in OBJ) to run down from its top row |
void obj(const SceneNode& node, Shape& shape) {
    const bool flip = node.getBool("flip_tex_coords", true);
    meshFile(node, shape, [flip](const std::string& path, VertexNormals normals) { return readObjMesh(path, normals, flip); });
}

// Keys of the `ply` shape:
// | key             | default  | range       | meaning                                                   |
// |-----------------|----------|-------------|-----------------------------------------------------------|
// | file            | required |             | the PLY file, ASCII or binary                             |
// | transform       | identity |             | places the mesh                                           |
// | face_normals    | false    | true, false | shade flat, whatever normals it holds                     |
// | compute_normals | false    | true, false | where it has no normals, Mitsuba's (by angle)             |
void ply(const SceneNode& node, Shape& shape) { meshFile(node, shape, &readPlyMesh); }

// Keys of the `serialized` shape:
// | key             | default  | range       | meaning                                                   |
// |-----------------|----------|-------------|-----------------------------------------------------------|
// | file            | required |             | the Mitsuba .serialized file                              |
// | shape_index     | 0        | [0, 2^31-1] | which of its meshes                                       |
// | transform       | identity |             | places the mesh                                           |
// | face_normals    | false    | true, false | shade flat, whatever normals it holds                     |
// | compute_normals | false    | true, false | where it has no normals, Mitsuba's (by angle)             |
void serialized(const SceneNode& node, Shape& shape) {
    const int index = node.getInt("shape_index", 0, 0, INT32_MAX);
    meshFile(node, shape, [index](const std::string& path, VertexNormals normals) { return readSerializedMesh(path, index, normals); });
}

}  // namespace

ShapeFactory findShapeFactory(const std::string& type) {
    static const Registry<ShapeFactory> registry = {
        {"rectangle", &rectangle}, {"cube", &cube}, {"disk", &disk}, {"sphere", &sphere}, {"obj", &obj}, {"ply", &ply}, {"serialized", &serialized}, {"cylinder", &cylinder},
    };
    return findFactory(registry, type);
}

}  // namespace spbpm
