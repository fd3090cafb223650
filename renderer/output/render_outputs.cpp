#include "output/render_outputs.h"
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include "output/atomic_file.h"
#include "output/exr.h"
#include "output/png.h"
#include "output/stats_json.h"
#include "film/error_estimate.h"

namespace spbpm {

std::vector<NamedChannel> renderExrLayers(const FilmAccumulator& film, const RenderStats& stats) {
    std::vector<NamedChannel> layers;
    if (std::isfinite(stats.estimatedError)) layers.push_back({"error.Y", errorImage(film)});
    for (int c = 0; c < kLightComponents; ++c) {
        if (!stats.effects.active.has(LightComponent(c))) continue;
        appendLayerChannels(layers, std::string(toString(LightComponent(c))), film.componentImage(LightComponent(c)));
    }
    return layers;
}

ExrMetadata exrMetadata(const Provenance& p, const RenderStats& stats) {
    ExrMetadata m;
    m.strings = {{"spbpm:version", p.version},         {"spbpm:commit", p.commit}, {"spbpm:commandLine", p.commandLine},
                 {"spbpm:host", p.host},               {"spbpm:started", p.started}, {"spbpm:ended", p.ended},
                 {"spbpm:scene", p.scene},             {"spbpm:settings", p.settings},
                 {"spbpm:sceneSha256", p.files.empty() ? "" : p.files.front().sha256},
                 {"spbpm:files", filesJson(p)},        {"spbpm:defines", definesJson(p)},
                 {"spbpm:stopReason", stats.stopReason}};
    m.numbers = {{"spbpm:seconds", stats.seconds}, {"spbpm:iterations", double(stats.iterations)}};
    if (std::isfinite(stats.estimatedError)) m.numbers.emplace_back("spbpm:estimatedError", stats.estimatedError);
    return m;
}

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
                        Provenance provenance, OutputSet which) {
    if (provenance.ended.empty()) provenance.ended = utcNow();
    // Each file is written whole beside its final name first; only then are all
    // renamed, the JSON last. So a failed write (a full disk) leaves every
    // previous output as it was, not a new EXR beside an old JSON.
    std::vector<std::pair<std::string, std::string>> staged;  // (temporary, final)
    auto stage = [&](const std::string& path) { return staged.emplace_back(path + ".tmp.staged", path).first; };
    try {
        const FloatImage image = film.image();
        if (which.exr) writeExr(stage(exrPath), image, renderExrLayers(film, stats), exrMetadata(provenance, stats));
        if (which.png) writePng(stage(withExtension(exrPath, ".png")), image, ocioConfigPath());
        writeStatsJson(stage(withExtension(exrPath, ".json")), stats, provenance);
    } catch (...) {
        std::error_code ignored;
        for (const auto& file : staged) std::filesystem::remove(file.first, ignored);
        throw;
    }
    for (const auto& [temporary, path] : staged) renameDurably(temporary, path);
}

}  // namespace spbpm
