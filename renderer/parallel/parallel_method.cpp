#include "parallel/parallel_method.h"
#include <stdexcept>
#include "parallel/pixel_masks.h"

namespace spbpm {

ParallelLayout arrangeThreads(ParallelMethod method, int threads, int groups, uint64_t photonBudget,
                              uint64_t pixelCount) {
    ParallelLayout layout;
    layout.photonBudget = photonBudget > 0 ? photonBudget : pixelCount;
    switch (method) {
        case ParallelMethod::Sync: layout.groups = 1; break;
        case ParallelMethod::Async: layout.groups = threads; break;
        case ParallelMethod::SemiSync:
            layout.groups = groups > 0 ? groups : threads;
            if (layout.groups > threads)
                throw std::invalid_argument("semisync: " + std::to_string(layout.groups) + " groups need at least as many threads, got " +
                                            std::to_string(threads) + " (set threads or groups)");
            if (layout.groups > kMaxMaskGroups) throw std::invalid_argument("semisync: at most 1024 groups");
            break;
    }
    layout.threadsPerGroup = threads / layout.groups;
    return layout;
}

}  // namespace spbpm
