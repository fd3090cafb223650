// Triangle meshes read from files, as Mitsuba 3 reads them: Wavefront OBJ
// (tinyobjloader, mesh_file.cpp), PLY, ASCII or binary (ply_file.cpp), and
// Mitsuba's serialized meshes (zlib, serialized_file.cpp). A vertex is one distinct
// (position, texture coordinate, normal) of the file, polygons are split as fans
// from their first vertex, and the vertex normals are the file's, or none (flat
// shading), or computed as Mitsuba computes them: each face's normal weighted by
// its angle at the vertex (Thuermer and Wuethrich 1998).
#pragma once
#include <string>
#include <vector>
#include "geometry/shape.h"

namespace spbpm {

enum class VertexNormals {
    File,     // the file's; flat where it has none
    Face,     // flat everywhere, whatever the file holds
    Computed  // the file's; where it has none, computed from the faces
};

/// Reads the mesh; throws std::runtime_error naming the file on anything it cannot use.
/// OBJ's v runs up the image; flipTexCoords (Mitsuba's default) turns it to run down
/// from the top row, as every other uv does.
TriangleMesh readObjMesh(const std::string& path, VertexNormals normals, bool flipTexCoords = true);
TriangleMesh readPlyMesh(const std::string& path, VertexNormals normals);
/// Mesh `shapeIndex` of a Mitsuba `.serialized` file (serialized_file.cpp); its
/// own face-normals flag shades it flat.
TriangleMesh readSerializedMesh(const std::string& path, int shapeIndex, VertexNormals normals);

// What the readers share:
/// Throws the readers' error: "cannot read 'PATH': REASON".
[[noreturn]] void failMeshFile(const std::string& path, const std::string& reason);
/// Throws unless path is a regular file (a folder or a device is no mesh).
void requireMeshFile(const std::string& path);
/// Polygon (i0, ..., in) as the fan (i0, i(k-1), ik), Mitsuba's split.
void addFan(TriangleMesh& mesh, const std::vector<uint32_t>& polygon);
/// The checks every file's mesh takes, then its normals as asked.
TriangleMesh finishedMesh(TriangleMesh mesh, VertexNormals normals, const std::string& path);

/// Angle-weighted vertex normals from the faces' windings; a vertex whose faces
/// are all degenerate gets none, and then the mesh shades flat.
void computeVertexNormals(TriangleMesh& mesh);

}  // namespace spbpm
