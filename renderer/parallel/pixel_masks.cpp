#include "parallel/pixel_masks.h"
#include <numeric>
#include <stdexcept>

namespace spbpm {

std::vector<std::vector<uint32_t>> makePixelMasks(int width, int height, int groups, Rng& rng) {
    if (groups < 1 || groups > kMaxMaskGroups) throw std::invalid_argument("pixel masks: groups must be in [1, 1024]");
    // A random permutation of the pattern's cells (Fisher-Yates); the cell at
    // position k of it belongs to group k % groups.
    std::vector<int> order(kMaxMaskGroups);
    std::iota(order.begin(), order.end(), 0);
    for (int k = kMaxMaskGroups - 1; k > 0; --k) std::swap(order[k], order[rng.nextUint() % uint32_t(k + 1)]);
    std::vector<int> owner(kMaxMaskGroups);
    for (int k = 0; k < kMaxMaskGroups; ++k) owner[order[k]] = k % groups;

    std::vector<std::vector<uint32_t>> masks(groups);
    for (auto& m : masks) m.reserve(size_t(width) * height / groups + kMaxMaskGroups);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            masks[owner[(y % kMaskPatternSize) * kMaskPatternSize + x % kMaskPatternSize]].push_back(
                uint32_t(y * width + x));
    return masks;
}

}  // namespace spbpm
