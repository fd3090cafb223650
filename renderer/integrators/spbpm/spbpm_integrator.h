// Stochastic progressive backward photon mapping: one iteration is the paper's
// four steps, over the pixels of a mask (here the whole image). The surface and
// the volume backward photon maps sit side by side, both normalized by the same
// count of forward rays.
#pragma once
#include "integrators/integrator.h"
#include "integrators/spbpm/backward_pass.h"
#include "integrators/spbpm/forward_pass.h"
#include "integrators/spbpm/photon_map.h"
#include "integrators/spbpm/volume_photon_map.h"

namespace spbpm {

class SpbpmIntegrator final : public Integrator {
public:
    SpbpmIntegrator(const Scene& scene, const RenderSettings& settings);
    void iterate(int64_t index, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) override;

private:
    void traceForwardRays(int64_t index, RayCounts& counts, TimeSplit& time);
    void formImage(int64_t index, std::vector<Rgb>& L, FilmAccumulator& film, RayCounts& counts) const;

    const Scene& scene_;
    const RenderSettings& settings_;
    BackwardPass backward_;
    ForwardPass forward_;
    BackwardPhotonMap map_;
    std::unique_ptr<VolumePhotonMap> volumeMap_;  // only in scenes with media
    std::vector<uint32_t> pixels_;
    uint64_t forwardRaysPerIteration_;
};

}  // namespace spbpm
