// Step 1 of an iteration: backward paths from the camera. Each goes through
// specular bounces (and null surfaces, and media without a collision) to its first
// non-specular vertex: a diffuse surface, or a real collision in a medium. It adds
// the emission seen on the way and the direct light there (MIS of light and BSDF
// or phase sampling), and leaves a surface or a volume backward photon there.
// Only the effects asked for are computed (trace.effects): no direct light
// without `direct`, no photon when no forward ray is wanted, and a path that
// collides in a medium without `volume` ends there with nothing.
#pragma once
#include <span>
#include <vector>
#include "core/random.h"
#include "scene/light_component.h"
#include "integrators/common/render_stats.h"
#include "integrators/common/trace_settings.h"
#include "integrators/common/path_radiance.h"
#include "integrators/spbpm/backward_photon.h"
#include "integrators/spbpm/spbpm_settings.h"
#include "integrators/spbpm/volume_photon.h"
#include "scene/scene.h"

namespace spbpm {

class BackwardPass {
public:
    BackwardPass(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm)
        : scene_(scene), trace_(trace), spbpm_(spbpm) {}

    struct Result {
        std::vector<ComponentRgb> direct;      // per traced pixel: Le_seen + Ld, in `pixels` order
        std::vector<BackwardPhoton> photons;   // surface photons
        std::vector<VolumePhoton> volumePhotons;  // at most one photon of either kind per traced pixel
    };

    /// Traces one backward path for each of `pixels` (indices into the film) in
    /// iteration `index`, with radius-squared factor radius2Factor (r_i^2 / r_1^2).
    Result trace(std::span<const uint32_t> pixels, int64_t index, double radius2Factor, RayCounts& counts) const;

private:
    /// Where a backward path ended: at a surface photon, a volume photon, or neither.
    struct PathEnd {
        enum class Kind { None, Surface, Volume } kind = Kind::None;
        BackwardPhoton surface;
        VolumePhoton volume;
        std::vector<NearbyPrimitive> nearby;  // scratch for the surface kernel's point query
    };
    /// One backward path: returns Le_seen + Ld (direct; volume at a collision)
    /// and says where it ended.
    ComponentRgb tracePath(uint32_t pixel, Rng& rng, float radius2Factor, PathEnd& end, RayCounts& counts) const;
    double volumeFootprintDistance(Vec3 p, const Medium* medium, double pathLength) const;
    /// Adds to L what the backward path gathers past the phase clip of its volume photon.
    void addPastTheClip(const VolumePhoton& at, const Medium* medium, Rng& rng, ComponentRgb& L, RayCounts& counts) const;

    const Scene& scene_;
    const TraceSettings& trace_;
    const SpbpmSettings& spbpm_;
};

}  // namespace spbpm
