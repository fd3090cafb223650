// Step 1 of an iteration: backward paths from the camera. Each goes through
// specular bounces to its first non-specular vertex, adding the emission seen on
// the way and the direct light there (MIS of light and BSDF sampling), and leaves
// a backward photon at that vertex.
#pragma once
#include <vector>
#include "core/random.h"
#include "integrators/common/render_stats.h"
#include "integrators/spbpm/backward_photon.h"
#include "scene/scene.h"

namespace spbpm {

class BackwardPass {
public:
    BackwardPass(const Scene& scene, const RenderSettings& settings) : scene_(scene), settings_(settings) {}

    struct Result {
        std::vector<Rgb> direct;               // per traced pixel: Le_seen + Ld, in `pixels` order
        std::vector<BackwardPhoton> photons;   // at most one per traced pixel
    };

    /// Traces one backward path for each of `pixels` (indices into the film) in
    /// iteration `index`, with radius-squared factor radius2Factor (r_i^2 / r_1^2).
    Result trace(const std::vector<uint32_t>& pixels, int64_t index, double radius2Factor, RayCounts& counts) const;

private:
    /// One backward path: returns Le_seen + Ld and fills photon when it found one.
    Rgb tracePath(uint32_t pixel, Rng& rng, float radius2Factor, BackwardPhoton& photon, bool& found,
                  RayCounts& counts) const;

    const Scene& scene_;
    const RenderSettings& settings_;
};

}  // namespace spbpm
