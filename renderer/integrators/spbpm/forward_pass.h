// Step 3 of an iteration: forward rays from the lights. Each leaves a light chosen
// in proportion to power, scatters by BSDF or phase sampling with Russian
// roulette, and after at least one scattering event offers its flux to the
// backward photon maps: at every non-specular surface hit to the surface map, and
// along every stretch inside a medium to the volume map. The first segment from
// the light is direct light, which the backward paths already have. Each
// deposit carries its light component; only those in trace.effects are made,
// and a path stops once none of what it could still deposit is wanted.
#pragma once
#include <functional>
#include "integrators/common/render_stats.h"
#include "integrators/common/trace_settings.h"
#include "integrators/spbpm/map_set.h"
#include "scene/scene.h"

namespace spbpm {

class ForwardPass {
public:
    /// weighMerges: spbpm-mis, whose deposits carry what their merges' weights need.
    ForwardPass(const Scene& scene, const TraceSettings& trace, bool weighMerges)
        : scene_(scene), trace_(trace), weighMerges_(weighMerges) {}

    /// Traces forward ray `rayIndex` of group `group` in iteration `index`, calling
    /// deposit for each of its depositing surface hits and depositBeam for each
    /// depositing piece in a medium.
    template <typename Deposit, typename DepositBeam>
    void trace(int64_t index, int group, uint64_t rayIndex, RayCounts& counts, Deposit&& deposit,
               DepositBeam&& depositBeam) const;
    /// Forward rays [begin, end) of group `group` in iteration `index`, their
    /// deposits collected in batch (cleared first).
    void traceBatch(int64_t index, int group, uint64_t begin, uint64_t end, ForwardBatch& batch, RayCounts& counts) const {
        batch.clear();
        for (uint64_t k = begin; k != end; ++k)
            trace(
                index, group, k, counts, [&](const ForwardHit& hit) { batch.hits.push_back(hit); },
                [&](const ForwardBeam& beam) { batch.beams.push_back(beam); });
        batch.rays = end - begin;
    }

private:
    const Scene& scene_;
    const TraceSettings& trace_;
    const bool weighMerges_;
};

}  // namespace spbpm

#include "integrators/spbpm/forward_pass_impl.h"
