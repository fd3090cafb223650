// The semi-synchronous method's pixel masks: K disjoint sets of pixels that
// together cover the image, one per synchronous group. A random 32x32 pattern
// gives each of its 1024 pixels to one group (1024 / K each, as equal as they
// can be) and is tiled over the image, so every group gets about 1/K of every
// region of the image and the groups' loads stay equal. The main thread draws
// new masks at every synchronization.
#pragma once
#include <cstdint>
#include <vector>
#include "core/random.h"

namespace spbpm {

inline constexpr int kMaskPatternSize = 32;
inline constexpr int kMaxMaskGroups = kMaskPatternSize * kMaskPatternSize;

/// masks[g] lists the pixels (y * width + x, ascending) of group g; groups <= 1024.
std::vector<std::vector<uint32_t>> makePixelMasks(int width, int height, int groups, Rng& rng);

}  // namespace spbpm
