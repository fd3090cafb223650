#include "output/live_preview.h"
#include <filesystem>
#include "output/exr.h"
#include "output/png.h"
#include "output/render_outputs.h"

namespace spbpm {

std::string previewPath(const std::string& exrPath) { return withExtension(exrPath, ".preview.exr"); }

void writePreview(const std::string& exrPath, const FilmAccumulator& film, const RenderStats& stats,
                  const Provenance& provenance) {
    const std::string exr = previewPath(exrPath);
    const FloatImage image = film.image();
    Provenance now = provenance;
    now.ended.clear();  // not ended: still rendering
    // The PNG first: whoever finds the EXR finds its PNG beside it.
    writePng(withExtension(exr, ".png"), image, ocioConfigPath());
    writeExr(exr, image, renderExrLayers(film, stats), exrMetadata(now, stats));
}

void removePreview(const std::string& exrPath) {
    const std::string exr = previewPath(exrPath);
    std::error_code ignored;
    std::filesystem::remove(exr, ignored);
    std::filesystem::remove(withExtension(exr, ".png"), ignored);
}

LivePreview::LivePreview(std::string exrPath, double interval, Provenance provenance, double resumedSeconds,
                         std::function<void(const std::string&)> warn)
    : exrPath_(std::move(exrPath)), interval_(interval), provenance_(std::move(provenance)), lastWrite_(resumedSeconds),
      warn_(std::move(warn)) {}

void LivePreview::phaseDone(const RenderStats& stats, const FilmAccumulator& film, bool now) {
    if (!enabled() || (!now && stats.seconds - lastWrite_ < interval_)) return;
    try {
        writePreview(exrPath_, film, stats, provenance_);
        lastWrite_ = stats.seconds;
    } catch (const std::exception& e) {
        if (warn_) warn_(std::string("no preview: ") + e.what());
    }
}

}  // namespace spbpm
