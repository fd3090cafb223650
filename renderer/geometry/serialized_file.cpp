// The reader of Mitsuba's `.serialized` meshes (Mitsuba's documentation gives
// the format): per mesh, an uncompressed header (uint16 0x041C, uint16 version 3
// or 4), then a zlib stream of
//   uint32 flags, [v4: the mesh's name, NUL-terminated], uint64 vertices,
//   uint64 triangles, positions, [normals], [texture coordinates], [colours]
//   (float or double, as the flags say), and uint32 indices (uint64 beyond
//   2^32 vertices);
// several meshes are concatenated, and the file ends with their offsets
// (uint64 each; uint32 in version 3) and their count (uint32). Little-endian.
// Every count is checked against the bytes there are, so a damaged file is an
// error, never a crash or an allocation it cannot back.
#include <zlib.h>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include "core/byte_reader.h"
#include "geometry/mesh_file.h"

namespace spbpm {
namespace {

constexpr uint16_t kFormat = 0x041C;
enum Flags : uint32_t {
    kHasNormals = 0x0001,
    kHasTexcoords = 0x0002,
    kHasColors = 0x0008,
    kFaceNormals = 0x0010,
    kDoublePrecision = 0x2000,
};

/// The file's little-endian values, failing past the end as a damaged mesh.
ByteReader reader(const std::string& path, const uint8_t* begin, size_t size) {
    return ByteReader(begin, size, "cannot read '" + path + "': the serialized mesh ends early");
}

/// A real of the file's precision, as a float.
float readReal(ByteReader& in, bool doublePrecision) { return doublePrecision ? float(in.read<double>()) : in.read<float>(); }

std::vector<uint8_t> readFile(const std::string& path) {
    requireMeshFile(path);
    std::ifstream in(path, std::ios::binary);
    if (!in) failMeshFile(path, "it cannot be opened");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Where mesh `index` starts: 0, or its offset from the end-of-file dictionary.
uint64_t meshOffset(const std::string& path, const std::vector<uint8_t>& file, uint16_t version, int index) {
    if (index == 0) return 0;
    ByteReader tail = reader(path, file.data() + file.size() - 4, 4);
    const uint32_t count = tail.read<uint32_t>();
    if (uint32_t(index) >= count)
        failMeshFile(path, "shape_index " + std::to_string(index) + " is past its " + std::to_string(count) + " meshes");
    const size_t entry = version == 4 ? 8 : 4, dictionary = size_t(count) * entry + 4;
    if (dictionary > file.size()) failMeshFile(path, "its end-of-file dictionary is damaged");
    ByteReader at = reader(path, file.data() + file.size() - dictionary + size_t(index) * entry, entry);
    const uint64_t offset = version == 4 ? at.read<uint64_t>() : at.read<uint32_t>();
    if (offset + 4 >= file.size()) failMeshFile(path, "mesh " + std::to_string(index) + "'s offset lies past the file's end");
    return offset;
}

/// The zlib stream from `offset` to its end, inflated.
std::vector<uint8_t> inflateMesh(const std::string& path, const std::vector<uint8_t>& file, uint64_t offset) {
    z_stream z{};
    if (inflateInit(&z) != Z_OK) failMeshFile(path, "zlib cannot start");
    z.next_in = const_cast<Bytef*>(file.data() + offset);
    z.avail_in = uInt(std::min<uint64_t>(file.size() - offset, UINT32_MAX));
    std::vector<uint8_t> out;
    int status = Z_OK;
    while (status == Z_OK) {
        const size_t done = out.size();
        out.resize(done + (size_t(1) << 20));
        z.next_out = out.data() + done;
        z.avail_out = uInt(out.size() - done);
        status = inflate(&z, Z_NO_FLUSH);
        out.resize(out.size() - z.avail_out);
    }
    inflateEnd(&z);
    if (status != Z_STREAM_END) failMeshFile(path, "its compressed data is damaged");
    return out;
}

}  // namespace

TriangleMesh readSerializedMesh(const std::string& path, int shapeIndex, VertexNormals normals) {
    const std::vector<uint8_t> file = readFile(path);
    if (file.size() < 8) failMeshFile(path, "it is too short for a serialized mesh");
    ByteReader header = reader(path, file.data(), 4);
    const uint16_t format = header.read<uint16_t>(), version = header.read<uint16_t>();
    if (format != kFormat) failMeshFile(path, "it is not a serialized mesh (no 0x041C header)");
    if (version != 3 && version != 4) failMeshFile(path, "serialized version " + std::to_string(version) + " is not 3 or 4");
    const uint64_t offset = meshOffset(path, file, version, shapeIndex);
    const std::vector<uint8_t> data = inflateMesh(path, file, offset + 4);
    ByteReader in = reader(path, data.data(), data.size());
    const uint32_t flags = in.read<uint32_t>();
    if (version == 4)
        while (in.read<char>() != 0) {}  // the mesh's name
    const uint64_t vertices = in.read<uint64_t>(), triangles = in.read<uint64_t>();
    const bool dp = flags & kDoublePrecision;
    if (vertices > UINT32_MAX) failMeshFile(path, "it has more than 2^32 vertices");  // their indices would be uint64
    const uint64_t real = dp ? 8 : 4, index = sizeof(uint32_t);
    // Everything the counts promise must be there before anything is allocated.
    const uint64_t perVertex = real * (3 + (flags & kHasNormals ? 3 : 0) + (flags & kHasTexcoords ? 2 : 0) + (flags & kHasColors ? 3 : 0));
    if (vertices > in.remaining() / perVertex || triangles > (in.remaining() - vertices * perVertex) / (3 * index))
        failMeshFile(path, "it promises more vertices or triangles than it holds");
    TriangleMesh mesh;
    mesh.positions.resize(vertices);
    for (Vec3& p : mesh.positions) p = {readReal(in, dp), readReal(in, dp), readReal(in, dp)};
    if (flags & kHasNormals) {
        mesh.normals.resize(vertices);
        for (Vec3& n : mesh.normals) n = {readReal(in, dp), readReal(in, dp), readReal(in, dp)};
    }
    if (flags & kHasTexcoords) {
        mesh.uvs.resize(vertices);
        for (Vec2& uv : mesh.uvs) uv = {readReal(in, dp), readReal(in, dp)};
    }
    in.skip(vertices * real * (flags & kHasColors ? 3 : 0));  // not rendered
    mesh.indices.resize(triangles * 3);
    for (uint32_t& i : mesh.indices) {
        i = in.read<uint32_t>();
        if (i >= vertices) failMeshFile(path, "a triangle names a vertex it does not hold");
    }
    return finishedMesh(std::move(mesh), flags & kFaceNormals ? VertexNormals::Face : normals, path);
}

}  // namespace spbpm
