// libFuzzer target: the scene loader (and the render settings) on arbitrary bytes,
// read as YAML, or as Mitsuba XML where SPBPM_FUZZ_SCENE_FILE ends in .xml (the
// mitsuba-scene target). Every input must load,
// or be refused with an exception that names the file; a crash, a hang, a
// sanitizer report or a leak is a bug. (scripts/fuzz.sh builds and runs it.)
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include "integrators/render_settings.h"
#include "scene/scene.h"

#ifndef SPBPM_FUZZ_SCENE_FILE
#define SPBPM_FUZZ_SCENE_FILE "fuzz/scene.yaml"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        spbpm::RenderSettings::ofScene(*spbpm::Scene::fromText(text, SPBPM_FUZZ_SCENE_FILE));
    } catch (const std::exception& e) {
        if (std::string(e.what()).find("fuzz/") == std::string::npos)  // the scene or a file it names
            throw std::logic_error(std::string("a rejection that does not name the file: ") + e.what());
    }
    return 0;
}
