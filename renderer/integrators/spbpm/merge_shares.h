// The shares of a volume photon's phase function p, split at the phase clip q,
// that the photon merges: below of min(p, q) and above of (p - q)+; the backward
// path traces the rest on (phase_mix.h). 1 and 1 is the paper's estimator.
#pragma once

namespace spbpm {

struct MergeShares {
    float below = 1, above = 1;
};

}  // namespace spbpm
