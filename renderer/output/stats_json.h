// OUT.json: what a render did, with at least the spec's fields (seconds,
// iterations, forward_rays, backward_paths, estimated_error, method, threads).
#pragma once
#include <string>
#include "integrators/common/render_stats.h"

namespace spbpm {

std::string statsToJson(const RenderStats& stats, const std::string& scenePath);
void writeStatsJson(const std::string& path, const RenderStats& stats, const std::string& scenePath);

}  // namespace spbpm
