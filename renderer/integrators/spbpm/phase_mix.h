// The phase clip's mix (docs/method.md, "The phase clip"). At a volume photon
// the phase function p, split at the clip q into b = min(p, q) and a = (p - q)+,
// has two estimators for each part: the photon's merge of the beams, M_b and
// M_a, and the backward path traced on from it, P_b and P_a. The photon merges
// shares lambda_b of b and lambda_a of a, the path traces the rest (a direction
// with density (1 - lambda_b) b + (1 - lambda_a) a, weight 1). Every pair of
// shares keeps the estimate's limit; the best minimizes the variance per photon,
// that is, the second moment of
//   E = lambda_b M_b + lambda_a M_a + T,   T the traced light (0 if not traced),
//   E[E^2] = sum_xy lambda_x lambda_y E[M_x M_y] + 2 sum_xy lambda_x (1 - lambda_y) E[M_x P_y]
//            + sum_y (1 - lambda_y) E[P_y L],
// with L = P_b + P_a the light along a direction drawn from p. The merges'
// covariances grow as 1 / r^2 while the radius shrinks, so the shares fall as
// the render goes on. A pilot measures the moments once, before the render, on
// iterations of its own that no image sees: M and P of one photon are
// independent given the photon, so E[M_x P_y] = E[I_x I_y] and the merges'
// covariance is E[M_x M_y] - E[M_x P_y]. The pilot depends on the scene and the
// settings only, so a resumed or split render chooses as the whole render would.
#pragma once
#include <cstdint>
#include <optional>
#include "integrators/common/trace_settings.h"
#include "integrators/spbpm/merge_shares.h"
#include "integrators/spbpm/spbpm_settings.h"
#include "scene/scene.h"

namespace spbpm {

/// Sums over the pilot's volume photons (luminance; index 0 below the clip, 1
/// above): the merges' covariances scaled to the render's forward-ray count at
/// the first radius, and the products with the traced light.
struct PhaseMixMoments {
    double mergeCovariance[2][2] = {};  // sum of M_x M_y - M_x P_y, symmetric
    double product[2][2] = {};          // sum of M_x P_y
    double tracedSquare[2] = {};        // sum of P_y L
    uint64_t photons = 0;
};

class PhaseMix {
public:
    /// The same shares in every iteration.
    static PhaseMix fixed(MergeShares shares);
    /// Shares per iteration from a pilot's moments; alpha is the radius schedule's.
    static PhaseMix fromMoments(const PhaseMixMoments& moments, double alpha);
    /// The mix the settings ask for: the pilot's choice (phase_clip_merge: auto)
    /// where a medium's phase function exceeds the clip, else all merged below the
    /// clip and the given share above it.
    static PhaseMix ofRender(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm);

    /// The shares for iteration `index` (from 0), to 0.05.
    MergeShares shares(int64_t index) const;
    /// The moments it chose from, when a pilot ran.
    const std::optional<PhaseMixMoments>& moments() const { return moments_; }

private:
    MergeShares fixed_;
    std::optional<PhaseMixMoments> moments_;
    double alpha_ = 2.0 / 3.0;
};

/// The pilot: a few iterations over at most 16384 pixels of the film, every
/// volume photon merging each part apart and its path always traced on.
PhaseMixMoments measurePhaseMix(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm);

}  // namespace spbpm
