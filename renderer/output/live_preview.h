// The live preview of a running render: OUT.preview.exr (the current estimate
// with the layers of the final EXR, its per-pixel error `error.Y` once it is
// estimated, and the render's provenance and progress in the header) and
// OUT.preview.png beside the final
// OUT.exr, each rewritten atomically, so that a person or a farm tool may open
// them at any moment and see a whole image.
#pragma once
#include <functional>
#include <string>
#include "film/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "output/provenance.h"

namespace spbpm {

/// OUT.preview.exr for OUT.exr; its PNG is withExtension(it, ".png").
std::string previewPath(const std::string& exrPath);

/// Rewrites the preview of the render whose outputs go to exrPath.
/// Throws std::runtime_error naming the file that could not be written.
void writePreview(const std::string& exrPath, const FilmAccumulator& film, const RenderStats& stats,
                  const Provenance& provenance);
/// Removes the preview (once the final outputs are written); a missing one is no error.
void removePreview(const std::string& exrPath);

/// Writes the preview every `interval` seconds of rendering (0: never) and
/// whenever asked to (at a checkpoint). A preview that cannot be written is
/// told through `warn` and tried again at the next phase: it never stops the render.
class LivePreview {
public:
    LivePreview(std::string exrPath, double interval, Provenance provenance, double resumedSeconds,
                std::function<void(const std::string&)> warn);
    /// After a phase; `now` forces a write (when interval is not 0).
    void phaseDone(const RenderStats& stats, const FilmAccumulator& film, bool now = false);
    bool enabled() const { return interval_ > 0; }

private:
    std::string exrPath_;
    double interval_;
    Provenance provenance_;
    double lastWrite_;
    std::function<void(const std::string&)> warn_;
};

}  // namespace spbpm
