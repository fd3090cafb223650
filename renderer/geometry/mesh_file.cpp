#include "geometry/mesh_file.h"
#include <tiny_obj_loader.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace spbpm {
void failMeshFile(const std::string& path, const std::string& reason) {
    throw std::runtime_error("cannot read '" + path + "': " + reason);
}

void requireMeshFile(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) failMeshFile(path, "it is not a file");
}

void addFan(TriangleMesh& mesh, const std::vector<uint32_t>& polygon) {
    for (size_t k = 2; k < polygon.size(); ++k) mesh.indices.insert(mesh.indices.end(), {polygon[0], polygon[k - 1], polygon[k]});
}

TriangleMesh finishedMesh(TriangleMesh mesh, VertexNormals normals, const std::string& path) {
    if (mesh.indices.empty()) failMeshFile(path, "it has no faces");
    for (Vec3 p : mesh.positions)
        if (!isFinite(p)) failMeshFile(path, "a vertex is not a finite number");
    for (Vec3 n : mesh.normals)
        if (!isFinite(n)) failMeshFile(path, "a vertex normal is not a finite number");
    for (Vec2 uv : mesh.uvs)
        if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) failMeshFile(path, "a texture coordinate is not a finite number");
    if (normals == VertexNormals::Face) mesh.normals.clear();
    if (normals == VertexNormals::Computed && mesh.normals.empty()) computeVertexNormals(mesh);
    return mesh;
}

TriangleMesh readObjMesh(const std::string& path, VertexNormals normals, bool flipTexCoords) {
    requireMeshFile(path);
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // the fans are Mitsuba's
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, config)) failMeshFile(path, reader.Error());
    const auto& attrib = reader.GetAttrib();
    TriangleMesh mesh;
    std::map<std::array<int, 3>, uint32_t> vertexOf;  // (v, vt, vn): one vertex of the mesh
    bool everyCornerHasANormal = !attrib.normals.empty(), everyCornerHasAUv = !attrib.texcoords.empty();
    for (const auto& shape : reader.GetShapes()) {
        size_t corner = 0;
        for (const auto count : shape.mesh.num_face_vertices) {
            std::vector<uint32_t> polygon;
            for (unsigned k = 0; k < unsigned(count); ++k, ++corner) {
                const tinyobj::index_t& idx = shape.mesh.indices.at(corner);
                if (idx.vertex_index < 0 || size_t(idx.vertex_index) * 3 >= attrib.vertices.size())
                    failMeshFile(path, "a face names a vertex it does not list");
                if (idx.normal_index < 0 || size_t(idx.normal_index) * 3 >= attrib.normals.size()) everyCornerHasANormal = false;
                if (idx.texcoord_index < 0 || size_t(idx.texcoord_index) * 2 >= attrib.texcoords.size()) everyCornerHasAUv = false;
                auto [it, added] = vertexOf.try_emplace({idx.vertex_index, idx.texcoord_index, idx.normal_index},
                                                        uint32_t(mesh.positions.size()));
                if (added) {
                    const float* v = &attrib.vertices[3 * size_t(idx.vertex_index)];
                    mesh.positions.push_back({v[0], v[1], v[2]});
                    const float* n = everyCornerHasANormal ? &attrib.normals[3 * size_t(idx.normal_index)] : nullptr;
                    mesh.normals.push_back(n ? Vec3{n[0], n[1], n[2]} : Vec3(0));
                    const float* t = everyCornerHasAUv ? &attrib.texcoords[2 * size_t(idx.texcoord_index)] : nullptr;
                    mesh.uvs.push_back(t ? Vec2{t[0], flipTexCoords ? 1 - t[1] : t[1]} : Vec2{});
                }
                polygon.push_back(it->second);
            }
            addFan(mesh, polygon);
        }
    }
    if (!everyCornerHasANormal) mesh.normals.clear();  // normals on some faces only: none
    if (!everyCornerHasAUv) mesh.uvs.clear();          // and so for texture coordinates
    return finishedMesh(std::move(mesh), normals, path);
}

void computeVertexNormals(TriangleMesh& mesh) {
    std::vector<Vec3> sums(mesh.positions.size(), Vec3(0));
    for (size_t t = 0; t < mesh.triangleCount(); ++t) {
        const uint32_t* i = &mesh.indices[3 * t];
        const Vec3 p[3] = {mesh.positions[i[0]], mesh.positions[i[1]], mesh.positions[i[2]]};
        const Vec3 n = cross(p[1] - p[0], p[2] - p[0]);
        if (!(lengthSquared(n) > 0)) continue;  // a degenerate face has no normal
        for (int j = 0; j < 3; ++j) {
            const Vec3 a = p[(j + 1) % 3] - p[j], b = p[(j + 2) % 3] - p[j];
            if (!(lengthSquared(a) > 0 && lengthSquared(b) > 0)) continue;
            const float angle = std::acos(std::clamp(dot(normalize(a), normalize(b)), -1.0f, 1.0f));
            sums[i[j]] += normalize(n) * angle;
        }
    }
    mesh.normals.resize(sums.size());
    for (size_t v = 0; v < sums.size(); ++v) mesh.normals[v] = lengthSquared(sums[v]) > 0 ? normalize(sums[v]) : Vec3(0);
}

}  // namespace spbpm
