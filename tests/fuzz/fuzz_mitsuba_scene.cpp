// libFuzzer target: the Mitsuba XML reader, its translation and the scene loader
// on arbitrary bytes. Every input must load, or be refused with an exception
// that names the file; a crash, a hang, a sanitizer report or a leak is a bug.
// (scripts/fuzz.sh builds and runs it.)
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include "integrators/render_settings.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        spbpm::RenderSettings::ofScene(*spbpm::Scene::fromText(text, "fuzz/scene.xml"));
    } catch (const std::exception& e) {
        if (std::string(e.what()).find("fuzz/") == std::string::npos)  // the scene or a file it names
            throw std::logic_error(std::string("a rejection that does not name the file: ") + e.what());
    }
    return 0;
}
