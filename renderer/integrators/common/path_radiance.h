// The path tracer's walk: next-event estimation and BSDF or phase sampling
// under MIS at every vertex, Russian roulette after a few bounces. A path starts
// at the camera (the path tracer), or at a vertex of a backward path that hands
// the rest of its path to it (SPBPM's phase clip). Each contribution goes to the
// component of light that the path's vertices give it (light_component.h).
#pragma once
#include "core/random.h"
#include "integrators/common/render_stats.h"
#include "integrators/common/scattering_vertex.h"
#include "integrators/common/trace_settings.h"
#include "scene/light_component.h"
#include "scene/scene.h"

namespace spbpm {

/// Where a path starts: a camera ray, or a ray leaving a vertex of another
/// estimator's path.
struct PathStart {
    Ray ray;
    const Medium* medium = nullptr;
    Rgb beta = Rgb(1);
    int segments = 1;                // the ray's segment, counted from the camera
    bool afterCollision = false;     // the path already collided in a medium: all it gathers is volume light
    bool emissionAtFirstHit = true;  // false: what the ray meets first was counted at its vertex
};

/// spbpm-mis: a backward path that leaves its photon at its first non-specular
/// vertex and goes on as the path tracer, its weights taking the photon's merges
/// into account (path_mis.h).
class PhotonAtFirstVertex {
public:
    /// What the path does past its photon.
    struct Left {
        double mergeDensity = 0;  // A N / continuation in the weights (path_mis.h); 0: no photon
        float continuation = 1;   // the probability that the path goes on beyond the photon's next vertex
    };
    /// Leaves the photon at v, reached from the camera in `segments` segments over
    /// `pathLength`, with throughput beta.
    virtual Left leave(const ScatteringVertex& v, Vec3 wo, Rgb beta, int segments, double pathLength) = 0;
    /// At the path's end: the light it gathered past its photon's direct light,
    /// weighted (the paths' share of what merges could also have found).
    virtual void wentOn(Rgb light) = 0;

protected:
    ~PhotonAtFirstVertex() = default;
};

/// The light the path gathers from its start on, times its throughput, split by
/// component (only those in trace.effects).
ComponentRgb pathRadiance(const Scene& scene, const TraceSettings& trace, const PathStart& start, Rng& rng,
                          RayCounts& counts, PhotonAtFirstVertex* photon = nullptr);

}  // namespace spbpm
