#include "output/render_outputs.h"
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include "output/exr.h"
#include "output/png.h"
#include "output/stats_json.h"

namespace spbpm {

std::string ocioConfigPath() {
    const char* dir = std::getenv("SPBPM_CONFIG_DIR");
    return std::string(dir ? dir : SPBPM_CONFIG_DIR) + "/ocio/config.ocio";
}

std::string withExtension(const std::string& path, const std::string& ext) {
    return std::filesystem::path(path).replace_extension(ext).string();
}

void prepareOutputFolder(const std::string& path) {
    const std::filesystem::path folder = std::filesystem::absolute(path).parent_path();
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    const std::string probe = (folder / (".spbpm-write-test." + std::to_string(getpid()))).string();
    if (FILE* f = std::fopen(probe.c_str(), "w")) {
        std::fclose(f);
        std::remove(probe.c_str());
        return;
    }
    throw std::runtime_error("cannot write to the output folder '" + folder.string() + "'");
}

void writeRenderOutputs(const std::string& exrPath, const FilmAccumulator& film, const RenderStats& stats,
                        const std::string& scenePath, OutputSet which) {
    const FloatImage image = film.image();
    if (which.exr) {
        std::vector<NamedChannel> layers;
        if (std::isfinite(stats.estimatedError)) layers.push_back({"error.Y", film.errorImage()});
        for (int c = 0; c < kLightComponents; ++c) {
            if (!stats.effects.active.has(LightComponent(c))) continue;
            const FloatImage layer = film.componentImage(LightComponent(c));
            const std::string name = kLightComponentNames[size_t(c)];
            for (int channel = 0; channel < 3; ++channel) {
                NamedChannel plane{name + "." + "RGB"[channel], std::vector<float>(layer.pixels.size())};
                for (size_t i = 0; i < layer.pixels.size(); ++i) plane.values[i] = (&layer.pixels[i].r)[channel];
                layers.push_back(std::move(plane));
            }
        }
        writeExr(exrPath, image, layers);
    }
    if (which.png) writePng(withExtension(exrPath, ".png"), image, ocioConfigPath());
    writeStatsJson(withExtension(exrPath, ".json"), stats, scenePath);
}

}  // namespace spbpm
