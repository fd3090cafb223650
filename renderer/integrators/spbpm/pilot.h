// What the pilots share (phase_mix.h, technique_budget.h): a few iterations of
// their own, before the render, that no image sees, over a spread-out part of
// the film. They depend on the scene and the settings only (their random streams
// lie beyond any render's iterations), so a resumed or split render chooses as
// the whole render would.
#pragma once
#include <cstdint>
#include <vector>
#include "integrators/spbpm/forward_pass.h"
#include "integrators/spbpm/map_set.h"
#include "scene/scene.h"

namespace spbpm {

/// The first pilot iteration's index: beyond any render's.
constexpr int64_t kPilotIndex = int64_t(1) << 50;

/// Every pixel of a small film, else `most` pixels spread evenly over it.
std::vector<uint32_t> pilotPixels(const Film& film, size_t most);

/// Forward rays [0, rays) of pilot iteration `index` processed against maps.
void traceForwardRays(const ForwardPass& forward, MapSet& maps, int64_t index, uint64_t rays, int maxDepth,
                      RayCounts& counts);

}  // namespace spbpm
