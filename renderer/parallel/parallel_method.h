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
#include <string>
#include "integrators/common/render_stats.h"

namespace spbpm {

enum class ParallelMethod { Sync, Async, SemiSync };

ParallelMethod parseParallelMethod(const std::string& name);  // sync | async | semisync

/// The groups, their threads and the photon budget for a method on T threads:
/// `groups` is semisync's K (0: one group per thread), `photonBudget` the most
/// backward photons held at once (0: one per pixel of the image). Throws
/// std::invalid_argument for more groups than threads.
ParallelLayout arrangeThreads(ParallelMethod method, int threads, int groups, uint64_t photonBudget,
                              uint64_t pixelCount);

/// The threads of group g: T / K, and one more for the first T % K groups.
inline int threadsOfGroup(int g, int threads, int groups) { return threads / groups + (g < threads % groups); }

}  // namespace spbpm
