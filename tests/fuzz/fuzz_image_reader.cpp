// libFuzzer target: the image reader (OpenImageIO's PNG, JPEG, OpenEXR and HDR
// readers behind readRgbImage) on arbitrary bytes, written to a file as a
// texture would be, under each extension in turn. Every input must read, or be
// refused with an exception that names the file; a crash, a hang, a sanitizer
// report or a leak is a bug. (scripts/fuzz.sh builds and runs it.)
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include "textures/image_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string folder = "/tmp/spbpm-fuzz-image-" + std::to_string(::getpid());
    static const bool made = (std::system(("mkdir -p " + folder).c_str()), true);
    (void)made;
    for (const std::string extension : {".png", ".jpg", ".exr", ".hdr"}) {
        const std::string path = folder + "/image" + extension;
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
        try {
            spbpm::readRgbImage(path, size > 0 && data[0] % 2);
        } catch (const std::runtime_error& e) {
            if (std::string(e.what()).find(path) == std::string::npos)
                throw std::logic_error(std::string("a rejection that does not name the file: ") + e.what());
        }
    }
    return 0;
}
