// libFuzzer target: the OpenVDB density-grid reader on corrupt files. The bytes
// are written to a file and loaded as the grid "density": the reader must load
// them or refuse them with an exception; a crash or a sanitizer report is a bug.
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include "media/density_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/spbpm-fuzz-" + std::to_string(::getpid()) + ".vdb";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        spbpm::DensityGrid::load(path, "density");
    } catch (const std::exception&) {
    }
    return 0;
}
