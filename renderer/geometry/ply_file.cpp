// The PLY reader (Greg Turk's format: ASCII, binary little- and big-endian):
// the `vertex` element's x, y, z (and nx, ny, nz when all three are there) and
// the `face` element's vertex_indices (or vertex_index) lists; other elements
// and properties are read past. spbpm reads PLY itself: Debian's assimp 5.2.5
// loops forever on some damaged files (tests/scenes/corrupt-ply-hang.ply, found
// by the fuzzer), and a scene must never hang the renderer.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cctype>
#include <cstring>
#include <iterator>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include "geometry/mesh_file.h"

namespace spbpm {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

const std::map<std::string, Scalar> kScalars = {
    {"char", Scalar::Int8},     {"int8", Scalar::Int8},     {"uchar", Scalar::UInt8},   {"uint8", Scalar::UInt8},
    {"short", Scalar::Int16},   {"int16", Scalar::Int16},   {"ushort", Scalar::UInt16}, {"uint16", Scalar::UInt16},
    {"int", Scalar::Int32},     {"int32", Scalar::Int32},   {"uint", Scalar::UInt32},   {"uint32", Scalar::UInt32},
    {"float", Scalar::Float32}, {"float32", Scalar::Float32}, {"double", Scalar::Float64}, {"float64", Scalar::Float64},
};

size_t sizeOf(Scalar s) {
    switch (s) {
        case Scalar::Int8: case Scalar::UInt8: return 1;
        case Scalar::Int16: case Scalar::UInt16: return 2;
        case Scalar::Int32: case Scalar::UInt32: case Scalar::Float32: return 4;
        case Scalar::Float64: return 8;
    }
    return 1;
}

struct Property {
    std::string name;
    Scalar type = Scalar::Float32;
    bool isList = false;
    Scalar countType = Scalar::UInt8;
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLittleEndian, BinaryBigEndian };

/// The file's bytes after the header, read value by value in the file's format.
class Body {
public:
    Body(std::string bytes, size_t start, Format format, const std::string& path)
        : bytes_(std::move(bytes)), at_(start), format_(format), path_(path) {}

    double read(Scalar type) {
        if (format_ == Format::Ascii) return readText(type);
        const size_t n = sizeOf(type);
        if (at_ + n > bytes_.size()) fail("the file ends before its elements do");
        unsigned char b[8];
        std::memcpy(b, bytes_.data() + at_, n);
        at_ += n;
        const bool swap = (format_ == Format::BinaryBigEndian) == (std::endian::native == std::endian::little);
        if (swap) std::reverse(b, b + n);
        switch (type) {
            case Scalar::Int8: return double(int8_t(b[0]));
            case Scalar::UInt8: return double(b[0]);
            case Scalar::Int16: return double(load<int16_t>(b));
            case Scalar::UInt16: return double(load<uint16_t>(b));
            case Scalar::Int32: return double(load<int32_t>(b));
            case Scalar::UInt32: return double(load<uint32_t>(b));
            case Scalar::Float32: return double(load<float>(b));
            case Scalar::Float64: return load<double>(b);
        }
        return 0;
    }

    [[noreturn]] void fail(const std::string& reason) const { failMeshFile(path_, reason); }

    /// The fewest bytes one value can take: a bound on what the rest of the file holds.
    size_t left() const { return bytes_.size() - at_; }

private:
    template <typename T>
    static T load(const unsigned char* b) {
        T v;
        std::memcpy(&v, b, sizeof v);
        return v;
    }

    double readText(Scalar type) {
        while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
        const size_t start = at_;
        while (at_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
        if (start == at_) fail("the file ends before its elements do");
        const std::string word = bytes_.substr(start, at_ - start);
        char* end = nullptr;
        const double v = std::strtod(word.c_str(), &end);
        if (end != word.c_str() + word.size()) fail("'" + word + "' is not a number");
        if (type != Scalar::Float32 && type != Scalar::Float64 && v != std::floor(v)) fail("'" + word + "' is not a whole number");
        return v;
    }

    std::string bytes_;
    size_t at_;
    Format format_;
    std::string path_;
};

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    size_t bodyStart = 0;
};

Header readHeader(const std::string& bytes, const std::string& path) {
    auto fail = [&](const std::string& reason) { failMeshFile(path, reason); };
    Header h;
    size_t at = 0;
    bool formatSeen = false;
    for (int line = 1;; ++line) {
        const size_t end = bytes.find('\n', at);
        if (end == std::string::npos) fail("its header has no end_header");
        std::string text = bytes.substr(at, end - at);
        if (!text.empty() && text.back() == '\r') text.pop_back();
        at = end + 1;
        std::istringstream words(text);
        std::string keyword;
        words >> keyword;
        const std::string where = "header line " + std::to_string(line) + ": ";
        if (line == 1) {
            if (keyword != "ply") fail("it is not a PLY file (it does not start with 'ply')");
        } else if (keyword == "format") {
            std::string format, version;
            words >> format >> version;
            if (format == "ascii") h.format = Format::Ascii;
            else if (format == "binary_little_endian") h.format = Format::BinaryLittleEndian;
            else if (format == "binary_big_endian") h.format = Format::BinaryBigEndian;
            else fail(where + "unknown format '" + format + "'");
            if (version != "1.0") fail(where + "version " + version + " (spbpm reads 1.0)");
            formatSeen = true;
        } else if (keyword == "element") {
            Element e;
            if (!(words >> e.name >> e.count)) fail(where + "expected 'element NAME COUNT'");
            h.elements.push_back(e);
        } else if (keyword == "property") {
            if (h.elements.empty()) fail(where + "a property before any element");
            Property p;
            std::string type;
            words >> type;
            if (type == "list") {
                std::string countType, itemType;
                words >> countType >> itemType >> p.name;
                if (!kScalars.count(countType) || !kScalars.count(itemType)) fail(where + "unknown list types");
                p.isList = true;
                p.countType = kScalars.at(countType);
                p.type = kScalars.at(itemType);
            } else {
                words >> p.name;
                if (!kScalars.count(type)) fail(where + "unknown type '" + type + "'");
                p.type = kScalars.at(type);
            }
            if (p.name.empty()) fail(where + "a property without a name");
            h.elements.back().properties.push_back(p);
        } else if (keyword == "end_header") {
            if (!formatSeen) fail("its header gives no format");
            h.bodyStart = at;
            return h;
        } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
            fail(where + "unknown keyword '" + keyword + "'");
        }
    }
}

int indexOf(const Element& e, const std::string& name) {
    for (size_t i = 0; i < e.properties.size(); ++i)
        if (e.properties[i].name == name) return int(i);
    return -1;
}

/// The vertex's texture coordinates under any of the names Mitsuba reads them by;
/// {-1, -1} when it has none.
std::array<int, 2> uvIndices(const Element& e) {
    static const char* kNames[4][2] = {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
    for (const auto& pair : kNames)
        if (int u = indexOf(e, pair[0]), v = indexOf(e, pair[1]); u >= 0 && v >= 0) return {u, v};
    return {-1, -1};
}

}  // namespace

TriangleMesh readPlyMesh(const std::string& path, VertexNormals normals) {
    requireMeshFile(path);
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Header header = readHeader(bytes, path);
    Body body(std::move(bytes), header.bodyStart, header.format, path);
    TriangleMesh mesh;
    bool sawVertices = false;
    for (const Element& e : header.elements) {
        // every row takes at least a byte (or a character and a space): a count
        // beyond what is left of the file is damage, not a reason to allocate
        if (e.count > body.left()) body.fail("element '" + e.name + "' counts more rows than the file holds");
        const bool vertex = e.name == "vertex", face = e.name == "face";
        const std::array<int, 3> xyz{indexOf(e, "x"), indexOf(e, "y"), indexOf(e, "z")};
        const std::array<int, 3> nxyz{indexOf(e, "nx"), indexOf(e, "ny"), indexOf(e, "nz")};
        const bool withNormals = vertex && nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
        const std::array<int, 2> uv = uvIndices(e);
        const bool withUvs = vertex && uv[0] >= 0;
        int indices = face ? indexOf(e, "vertex_indices") : -1;
        if (face && indices < 0) indices = indexOf(e, "vertex_index");
        if (vertex) {
            if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) body.fail("its vertices have no x, y and z");
            sawVertices = true;
        }
        if (face && (indices < 0 || !e.properties[size_t(indices)].isList))
            body.fail("its faces have no vertex_indices list");
        std::vector<double> row(e.properties.size());
        std::vector<uint32_t> polygon;
        for (uint64_t r = 0; r < e.count; ++r) {
            for (size_t k = 0; k < e.properties.size(); ++k) {
                const Property& p = e.properties[k];
                if (!p.isList) {
                    row[k] = body.read(p.type);
                    continue;
                }
                const double n = body.read(p.countType);
                if (n < 0 || n > double(body.left())) body.fail("a list counts more values than the file holds");
                if (int(k) == indices) polygon.clear();
                for (int i = 0; i < int(n); ++i) {
                    const double v = body.read(p.type);
                    if (int(k) != indices) continue;
                    if (v < 0 || v >= double(mesh.positions.size())) body.fail("a face names a vertex it does not list");
                    polygon.push_back(uint32_t(v));
                }
            }
            if (vertex) {
                mesh.positions.push_back({float(row[size_t(xyz[0])]), float(row[size_t(xyz[1])]), float(row[size_t(xyz[2])])});
                if (withNormals)
                    mesh.normals.push_back({float(row[size_t(nxyz[0])]), float(row[size_t(nxyz[1])]), float(row[size_t(nxyz[2])])});
                if (withUvs) mesh.uvs.push_back({float(row[size_t(uv[0])]), float(row[size_t(uv[1])])});
            }
            if (face) addFan(mesh, polygon);
        }
    }
    if (!sawVertices) body.fail("it has no vertex element");
    return finishedMesh(std::move(mesh), normals, path);
}

}  // namespace spbpm
