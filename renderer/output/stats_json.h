// OUT.json: what a render did, with at least the spec's fields (seconds,
// iterations, forward_rays, backward_paths, estimated_error, method, threads).
#pragma once
#include <string>
#include "integrators/common/render_stats.h"
#include "output/provenance.h"

namespace spbpm {

/// With a provenance, the record of a finished render (OUT.json): it adds
/// "provenance" (output/provenance.h); without, that of one in progress (a
/// checkpoint's, a batch job's live status).
std::string statsToJson(const RenderStats& stats, const std::string& scenePath, const Provenance* provenance = nullptr);
/// Reads back what statsToJson wrote (for checkpoints, the batch's status and
/// report): the counts, the time split, the history and the totals; an estimate
/// written as null reads as infinite. Throws std::runtime_error for text that is
/// not such a record.
RenderStats statsFromJson(const std::string& text);
void writeStatsJson(const std::string& path, const RenderStats& stats, const Provenance& provenance);

}  // namespace spbpm
