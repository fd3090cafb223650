// libFuzzer target: the `vol` medium (Mitsuba's .vol grids: media/vol_file.h, the
// grid of cells and its majorants) on arbitrary bytes, written to a file as a
// scene's grid would be. Every input must load, or be refused with a scene error
// that names the file; a crash, a hang, a sanitizer report or a leak is a bug.
// (scripts/fuzz.sh builds and runs it.)
#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include "core/scene_error.h"
#include "core/scene_node.h"
#include "media/medium.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/spbpm-fuzz-vol-" + std::to_string(::getpid()) + ".vol";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    const bool fileBox = size > 0 && data[size - 1] % 2;
    try {
        spbpm::createMedium("m", spbpm::SceneNode::parse("m: {type: vol, file: " + path + ", use_grid_bbox: " +
                                                             (fileBox ? "true" : "false") + "}\n",
                                                         "/tmp/fuzz.yaml")
                                     .child("m"));
    } catch (const spbpm::SceneError& e) {
        if (std::string(e.what()).find(path) == std::string::npos)
            throw std::logic_error(std::string("a rejection that does not name the file: ") + e.what());
    }
    return 0;
}
