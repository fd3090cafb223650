// The files a finished render leaves: OUT.exr (the linear image, the per-pixel
// error layer `error.Y` once the error is estimated, and a layer per light
// component computed, `direct.R` ... `volume.B`, which sum to the image), OUT.png (the
// display image through the OpenColorIO config) and OUT.json (what the render did).
#pragma once
#include <string>
#include "film/film_accumulator.h"
#include "output/exr.h"
#include "integrators/common/render_stats.h"
#include "output/provenance.h"

namespace spbpm {

/// Which images to write; OUT.json is always written.
struct OutputSet {
    bool exr = true, png = true;
};

/// The shipped OpenColorIO config (SPBPM_CONFIG_DIR overrides where configs live).
std::string ocioConfigPath();
std::string withExtension(const std::string& path, const std::string& ext);

/// Makes the folder `path` will be written to and checks it can be written
/// to, before any time is spent rendering: a render must not be lost to a typo.
void prepareOutputFolder(const std::string& path);

/// Writes exrPath and its .png and .json siblings, each atomically, with the
/// render's provenance in the JSON and the EXR's header (its `ended` set now
/// when empty). Throws std::runtime_error naming the file that could not be written.
void writeRenderOutputs(const std::string& exrPath, const FilmAccumulator& film, const RenderStats& stats,
                        Provenance provenance, OutputSet which = {});

/// The EXR's layers beside the image: `error.Y` once the error is estimated,
/// and a layer per light component computed.
std::vector<NamedChannel> renderExrLayers(const FilmAccumulator& film, const RenderStats& stats);

/// The header of a render's EXR: its provenance, and how far it got (spbpm:seconds ...).
ExrMetadata exrMetadata(const Provenance& provenance, const RenderStats& stats);

}  // namespace spbpm
