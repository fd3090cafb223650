// libFuzzer target: the mesh readers (spbpm's PLY and serialized readers, OBJ
// through tinyobjloader) on arbitrary bytes, written to a file as a scene's
// mesh would be. Every input must read, or be refused with an exception that names the
// file; a crash, a hang, a sanitizer report or a leak is a bug.
// (scripts/fuzz.sh builds and runs it.)
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include "geometry/mesh_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string folder = "/tmp/spbpm-fuzz-mesh-" + std::to_string(::getpid());
    static const bool made = (std::system(("mkdir -p " + folder).c_str()), true);
    (void)made;
    for (const std::string extension : {".ply", ".obj", ".serialized"}) {
        const std::string path = folder + "/mesh" + extension;
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
        try {
            if (extension == ".ply") spbpm::readPlyMesh(path, spbpm::VertexNormals::Computed);
            else if (extension == ".obj") spbpm::readObjMesh(path, spbpm::VertexNormals::Computed);
            else spbpm::readSerializedMesh(path, size > 0 ? data[0] % 3 : 0, spbpm::VertexNormals::Computed);
        } catch (const std::runtime_error& e) {
            if (std::string(e.what()).find(path) == std::string::npos)
                throw std::logic_error(std::string("a rejection that does not name the file: ") + e.what());
        }
    }
    return 0;
}
