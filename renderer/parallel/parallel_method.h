// The three parallelization methods of the paper (section 2), as arrangements of
// synchronous groups (integrators/spbpm/synchronous_group.h):
//   sync      one group of all T threads over the whole image, one set of maps
//             holding the whole photon budget;
//   async     T groups of one thread, each rendering the whole image on its own
//             with budget / T photons: maps T times smaller, nothing shared;
//   semisync  K groups of about T / K threads over K disjoint random masks, each
//             with the budget share of its mask, sharing their maps (map_sharing.h).
#pragma once
#include <cstdint>
#include <optional>
#include "core/enum_names.h"

namespace spbpm {

enum class ParallelMethod { Sync, Async, SemiSync };
inline constexpr EnumNames<ParallelMethod, 3> kParallelMethodNames{
    {{{ParallelMethod::Sync, "sync"}, {ParallelMethod::Async, "async"}, {ParallelMethod::SemiSync, "semisync"}}}};

/// The order in which semisync groups open and close their maps
/// (map_sharing.h): the paper's (open, quota, close, then the next backward
/// paths), or overlapped (a group's maps stay open through its next backward paths).
enum class MapSharingOrder { Paper, Overlapped };
inline constexpr EnumNames<MapSharingOrder, 2> kMapSharingOrderNames{
    {{{MapSharingOrder::Paper, "paper"}, {MapSharingOrder::Overlapped, "overlapped"}}}};

/// How the threads were arranged: K synchronous groups of M threads each (the
/// first groups get one more where the threads do not divide), and the most
/// backward photons held at once, all maps together.
struct ParallelLayout {
    int groups = 1, threadsPerGroup = 1;
    uint64_t photonBudget = 0;
    std::optional<MapSharingOrder> mapSharing;  // none: every group's maps are its own
};

/// The groups, their threads and the photon budget for a method on T threads:
/// `groups` is semisync's K (0: one group per thread), `photonBudget` the most
/// backward photons held at once (0: one per pixel of the image). Throws
/// std::invalid_argument for more groups than threads.
ParallelLayout arrangeThreads(ParallelMethod method, int threads, int groups, uint64_t photonBudget,
                              uint64_t pixelCount);

/// The threads of group g: T / K, and one more for the first T % K groups.
inline int threadsOfGroup(int g, int threads, int groups) { return threads / groups + (g < threads % groups); }

}  // namespace spbpm
