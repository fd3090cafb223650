// A render's checkpoint: all a render needs to go on where it stopped, so that
// a render that is killed, or stopped by a signal, loses at most the time since
// its last checkpoint. The file holds
//     "spbpm-checkpoint 2\n", the estimator fingerprint and "\n",
//     the stats as JSON (8-byte length first), the film's state,
//     and an FNV-1a 64-bit checksum of everything before it,
// and is written atomically: a reader sees the previous checkpoint or the new one.
#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include "film/film_accumulator.h"
#include "integrators/common/render_stats.h"
#include "integrators/render_settings.h"

namespace spbpm {

/// What every iteration's estimate depends on: the scene file's bytes, the film
/// size, the settings that change an iteration (integrator, seed, depth,
/// effects and SPBPM's own) and the slice of iterations traced. Iterations rendered under one fingerprint may be summed into
/// one film whatever the method, threads, time limit or target; resuming under
/// another would mix two estimators. (The meshes and grids a scene names are
/// not hashed: replacing one under the same name is not detected.)
std::string estimatorFingerprint(const std::string& sceneFile, int width, int height, const RenderSettings& settings);

void writeCheckpoint(const std::string& path, const std::string& fingerprint, const RenderStats& stats,
                     const FilmAccumulator& film);

/// Why a checkpoint cannot be resumed from: corrupt, or of another estimator.
struct CheckpointError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Restores `film` from the checkpoint at path and returns its stats; nullopt
/// when there is none. Throws CheckpointError (film untouched) when the file is
/// corrupt or was written under another fingerprint.
std::optional<RenderStats> readCheckpoint(const std::string& path, const std::string& fingerprint,
                                          FilmAccumulator& film);

}  // namespace spbpm
