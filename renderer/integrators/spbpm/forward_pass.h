// Step 3 of an iteration: forward rays from the lights. Each leaves a light chosen
// in proportion to power, scatters by BSDF sampling with Russian roulette, and at
// every non-specular hit after at least one scattering event offers its flux to
// the backward photon maps. The first hit from the light is direct light, which
// the backward paths already have.
#pragma once
#include <functional>
#include "integrators/common/render_stats.h"
#include "integrators/spbpm/photon_map.h"
#include "scene/scene.h"

namespace spbpm {

class ForwardPass {
public:
    ForwardPass(const Scene& scene, const RenderSettings& settings) : scene_(scene), settings_(settings) {}

    /// Traces forward ray `rayIndex` of iteration `index`, calling deposit for each of
    /// its depositing hits.
    template <typename Deposit>
    void trace(int64_t index, uint64_t rayIndex, RayCounts& counts, Deposit&& deposit) const;

private:
    const Scene& scene_;
    const RenderSettings& settings_;
};

}  // namespace spbpm

#include "integrators/spbpm/forward_pass_impl.h"
