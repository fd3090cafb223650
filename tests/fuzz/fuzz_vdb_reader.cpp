// libFuzzer target: the OpenVDB density-grid reader on corrupt files. The bytes
// are written to a file and loaded as the grid "density": the reader must load
// them or refuse them with an error naming the file; a crash, a sanitizer
// report or an anonymous error is a bug. OpenVDB itself reads in a child
// process (DensityGrid::load), so that its own crashes on damaged files are
// refusals too. With SPBPM_FUZZ_KEEP_CRASHES=DIR, every input on which
// OpenVDB's reader crashed is copied into DIR (for regression tests).
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include "media/density_grid.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/spbpm-fuzz-" + std::to_string(::getpid()) + ".vdb";
    static const char* keep = std::getenv("SPBPM_FUZZ_KEEP_CRASHES");
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        spbpm::DensityGrid::load(path, "density");
    } catch (const std::exception& e) {
        const std::string message = e.what();
        if (message.find(path) == std::string::npos) throw std::logic_error("a rejection that does not name the file: " + message);
        if (keep && message.find("OpenVDB's reader crashed") != std::string::npos) {
            static int kept = 0;
            std::filesystem::copy_file(path, std::string(keep) + "/crash-" + std::to_string(kept++) + ".vdb",
                                       std::filesystem::copy_options::overwrite_existing);
        }
    }
    return 0;
}
