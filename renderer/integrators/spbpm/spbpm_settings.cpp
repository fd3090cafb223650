#include "integrators/spbpm/spbpm_settings.h"
#include <cstdio>
#include <cmath>
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {

void SpbpmSettings::read(const SceneNode& node) {
    method = node.getEnum("method", method, kParallelMethodNames);
    groups = node.getInt("groups", groups, 0, 1024);
    mapSharing = node.getEnum("map_sharing", mapSharing, kMapSharingOrderNames);
    photonBudget = uint64_t(node.getInt64("photon_budget", int64_t(photonBudget), 0, int64_t(1) << 40));
    forwardRaysPerPixel = node.getNumberIn("forward_rays_per_pixel", forwardRaysPerPixel, 1e-3, 1e4);
    alpha = node.getNumberIn("alpha", alpha, 0.01, 0.99);
    initialRadiusPixels = node.getNumberIn("initial_radius", initialRadiusPixels, 1e-3, 1e3);
    if (node.has("edge_probes")) node.failAt("edge_probes", "no longer a setting: kernel_edges (true or false) replaced it");
    kernelEdges = node.getBool("kernel_edges", kernelEdges);
    phaseClip = node.getNumberIn("phase_clip", phaseClip, 0, 1e6);
    if (phaseClip > 0 && phaseClip < 0.1) node.failAt("phase_clip", "must be 0 (no clip) or at least 0.1");
    if (auto share = node.optionalChild("phase_clip_merge"); share && share->asString() == "auto") phaseClipMerge.reset();
    else if (share) phaseClipMerge = node.getNumberIn("phase_clip_merge", 1, 0, 1);
    pathContinuation = node.getNumberIn("path_continuation", pathContinuation, 0, 1);
    // Whoever writes n or q gets them, unless they ask for auto too.
    if (node.has("forward_rays_per_pixel") || node.has("path_continuation")) techniqueBudget = TechniqueBudgetKind::Fixed;
    techniqueBudget = node.getEnum("technique_budget", techniqueBudget, kTechniqueBudgetNames);
}

float SpbpmSettings::phaseMax() const {
    return phaseClip > 0 ? float(phaseClip / (4 * kPi)) : INFINITY;
}

std::string SpbpmSettings::text() const {
    char buf[256];
    std::snprintf(buf, sizeof buf, "method %s groups %d map_sharing %s photon_budget %llu ",
                  std::string(kParallelMethodNames.name(method)).c_str(), groups,
                  std::string(kMapSharingOrderNames.name(mapSharing)).c_str(), (unsigned long long)photonBudget);
    return buf + estimatorText();
}

std::string SpbpmSettings::estimatorText() const {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "forward_rays_per_pixel %.17g alpha %.17g initial_radius %.17g kernel_edges %d phase_clip %.17g "
                  "phase_clip_merge %.17g path_continuation %.17g technique_budget %s",
                  forwardRaysPerPixel, alpha, initialRadiusPixels, int(kernelEdges), phaseClip, phaseClipMerge.value_or(-1),
                  pathContinuation, std::string(kTechniqueBudgetNames.name(techniqueBudget)).c_str());
    return buf;
}

}  // namespace spbpm
