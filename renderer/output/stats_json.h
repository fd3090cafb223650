// OUT.json: what a render did, with at least the spec's fields (seconds,
// iterations, forward_rays, backward_paths, estimated_error, method, threads).
#pragma once
#include <string>
#include "integrators/common/render_stats.h"

namespace spbpm {

std::string statsToJson(const RenderStats& stats, const std::string& scenePath);
/// Reads back what statsToJson wrote (for checkpoints, the batch's status and
/// report): the counts, the time split, the history and the totals; an estimate
/// written as null reads as infinite. Throws std::runtime_error for text that is
/// not such a record.
RenderStats statsFromJson(const std::string& text);
void writeStatsJson(const std::string& path, const RenderStats& stats, const std::string& scenePath);

}  // namespace spbpm
