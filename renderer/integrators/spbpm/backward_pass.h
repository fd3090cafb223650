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
#include "integrators/spbpm/merge_shares.h"
#include "integrators/spbpm/spbpm_settings.h"
#include "integrators/spbpm/volume_photon.h"
#include "scene/scene.h"

namespace spbpm {

class BackwardPass {
public:
    BackwardPass(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm)
        : scene_(scene), trace_(trace), spbpm_(spbpm) {}

    /// The light a pilot's path traced on, split as its direction's p is: below
    /// the clip, min(p, q) / p of it, and above, (p - q)+ / p.
    struct Traced {
        Rgb below, above;
    };
    struct Result {
        std::vector<ComponentRgb> direct;      // per traced pixel: Le_seen + Ld, in `pixels` order
        std::vector<BackwardPhoton> photons;   // surface photons
        std::vector<VolumePhoton> volumePhotons;  // at most one photon of either kind per traced pixel
        std::vector<Traced> traced;            // the pilot's: per traced pixel, what its path traced on
    };
    /// How an iteration shares the phase function at a volume photon between the
    /// merge and the path traced on (phase_mix.h): the photon merges
    /// below min(p, q) + above (p - q)+, the path traces the rest. The pilot's
    /// photons merge nothing and its paths always go on (a direction from p),
    /// keeping what they gather apart (Result::traced).
    struct ClipShare {
        MergeShares merge;
        bool pilot = false;
    };

    /// spbpm-mis: what an iteration plans for its merges (path_mis.h): the forward
    /// rays N in their weights (0: no photon, the path tracer's walk and weights)
    /// and the probability that a path goes on beyond the vertex after its photon.
    struct MergePlan {
        double forwardRays = 0;
        double continuation = 1;
    };

    /// Traces one backward path for each of `pixels` (indices into the film) in
    /// iteration `index`, with radius-squared factor radius2Factor (r_i^2 / r_1^2).
    /// spbpm-mis: the paths go on past their photons as `plan` says.
    Result trace(std::span<const uint32_t> pixels, int64_t index, double radius2Factor, ClipShare share, MergePlan plan,
                 RayCounts& counts) const;

private:
    /// Where a backward path ended: at a surface photon, a volume photon, or neither.
    struct PathEnd {
        enum class Kind { None, Surface, Volume } kind = Kind::None;
        BackwardPhoton surface;
        VolumePhoton volume;
        std::vector<NearbyPrimitive> nearby;  // scratch for the surface kernel's point query
        Traced traced;  // the pilot's: what the path gathered past its volume photon
    };
    /// One backward path: returns Le_seen + Ld (direct; volume at a collision)
    /// and says where it ended.
    ComponentRgb tracePath(uint32_t pixel, Rng& rng, float radius2Factor, ClipShare share, PathEnd& end,
                           RayCounts& counts) const;
    /// spbpm-mis's backward path: the path tracer's, leaving the photon on its way;
    /// returns all the light it gathered.
    ComponentRgb tracePathOn(uint32_t pixel, Rng& rng, float radius2Factor, MergePlan plan, PathEnd& end,
                             RayCounts& counts) const;
    float radius2(double distance, float radius2Factor) const;
    /// A photon on the hit that scatters by `material` (its shape's, or the part of it the path chose).
    void leaveSurfacePhoton(const SurfaceHit& hit, const Material& material, Vec3 wo, Rgb beta, int segments,
                            double pathLength, float radius2Factor, PathEnd& end) const;
    void leaveVolumePhoton(Vec3 p, const Medium* medium, Vec3 wo, Rgb beta, int segments, double pathLength,
                           float radius2Factor, MergeShares merge, PathEnd& end, RayCounts& counts) const;
    double volumeFootprintDistance(Vec3 p, const Medium* medium, double pathLength) const;
    /// What the backward path gathers going on from its volume photon, in a
    /// direction with density traced.of(p) (the pilot's: p); split as Traced.
    Traced traceOn(const VolumePhoton& at, const Medium* medium, const PhaseFunction::Split& traced, Rng& rng,
                   RayCounts& counts) const;

    const Scene& scene_;
    const TraceSettings& trace_;
    const SpbpmSettings& spbpm_;
};

}  // namespace spbpm
