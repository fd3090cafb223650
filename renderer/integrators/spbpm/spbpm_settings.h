// SPBPM's own render settings (extensions of the spec), beside the settings
// every integrator reads (integrators/common/trace_settings.h): how the threads
// are arranged and share their maps, and the estimator's constants.
//
// Keys of the `render` block:
// | key                    | default    | range                       | meaning                                                         |
// |------------------------|------------|-----------------------------|-----------------------------------------------------------------|
// | method                 | semisync   | sync, async, semisync       | the parallelization method                                      |
// | groups                 | 0          | [0, 1024], at most threads  | semisync's synchronous groups; 0 = one per thread               |
// | map_sharing            | overlapped | paper, overlapped           | the order in which semisync groups open and close their maps    |
// | photon_budget          | 0          | [0, 2^40]                   | the most backward photons held at once; 0 = one per pixel       |
// | forward_rays_per_pixel | 4          | [0.001, 10000]              | forward rays per iteration, per pixel of the film               |
// | alpha                  | 2/3        | [0.01, 0.99]                | the radius reduction of the progressive radius sequence         |
// | initial_radius         | 3          | [0.001, 1000]               | the first iteration's photon radius, in pixel footprints        |
// | kernel_edges           | true       | true, false                 | kernels cut by walls and edges; false: the full disk and ball   |
// | edge_probes            | (removed)  |                             | an error: kernel_edges replaced it                              |
// | phase_clip             | 4          | 0, or [0.1, 1e6]            | volume photons' phase clip, in units of 1/(4 pi); 0: no clip    |
// | phase_clip_merge       | auto       | auto, or [0, 1]             | auto: the pilot's shares; else the share merged above the clip |
// | path_continuation      | 1          | [0, 1]                      | spbpm-mis: how often a backward path goes on past its photon    |
// | technique_budget       | auto (*)   | auto, fixed                 | spbpm-mis: auto chooses both of the above per iteration         |
//
// (*) fixed where the scene gives forward_rays_per_pixel or path_continuation:
// whoever writes a number gets it. auto (technique_budget.h) measures the scene
// in a pilot and gives each iteration the forward rays and the continuation of
// least variance times cost; spbpm itself always traces the numbers above.
//
// Under spbpm-mis the phase clip is not used: the MIS weights share every
// direction of p between the merge and the path going on.
//
// The phase clip splits the phase function p of a collision where a backward
// path leaves its volume photon into min(p, q) and (p - q)+; each part is shared
// between the photon's merge of the beams and the backward path traced on as a
// path tracer (phase_mix.h). A beam estimate's variance grows with p^2:
// 4 pi integral(p^2) over the sphere is 2.2 times the isotropic value at
// g = 0.5, 5.7 at 0.7, 50 at 0.9. Which estimator wins depends on the lighting:
// `auto` chooses the shares per iteration from a pilot (docs/method.md, "The phase clip").
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include "parallel/parallel_method.h"

namespace spbpm {

class SceneNode;

enum class TechniqueBudgetKind { Auto, Fixed };
inline constexpr EnumNames<TechniqueBudgetKind, 2> kTechniqueBudgetNames{
    {{{TechniqueBudgetKind::Auto, "auto"}, {TechniqueBudgetKind::Fixed, "fixed"}}}};

struct SpbpmSettings {
    ParallelMethod method = ParallelMethod::SemiSync;
    int groups = 0;                    // semisync's synchronous groups; 0 = one per thread
    MapSharingOrder mapSharing = MapSharingOrder::Overlapped;  // semisync
    uint64_t photonBudget = 0;         // most backward photons held at once, all maps together; 0 = one per pixel
    double forwardRaysPerPixel = 4.0;  // forward rays per iteration, per pixel of the image
    double alpha = 2.0 / 3.0;          // radius reduction of probabilistic PPM
    double initialRadiusPixels = 3.0;  // r_1 in pixel footprints at the backward photon
    bool kernelEdges = true;           // kernels cut by the walls and edges near each backward photon
    double phaseClip = 4;              // 4 pi q, the clip of volume photons' phase functions; 0: no clip
    std::optional<double> phaseClipMerge;  // the share above the clip that photons merge; none: auto
    /// integrator spbpm-mis (not a key: the integrator sets it): backward paths go
    /// on past their photons as the path tracer, and every contribution takes its
    /// MIS weight (integrators/common/path_mis.h).
    bool continuePaths = false;
    /// spbpm-mis: the probability that a backward path goes on beyond the vertex
    /// after its photon (0: SPBPM's estimator, merges only past the direct light).
    double pathContinuation = 1;
    /// spbpm-mis: whether each iteration's n and q are chosen (technique_budget.h).
    TechniqueBudgetKind techniqueBudget = TechniqueBudgetKind::Auto;

    /// q, the most phase a volume photon merges (infinite without a clip).
    float phaseMax() const;

    /// Reads the keys of the table above that node has (leaving the others as
    /// they are); the caller finishes the node.
    void read(const SceneNode& node);
    /// Every setting as text, in a fixed order (to tell whether two differ).
    std::string text() const;
    /// The settings that change an iteration's estimate (not how it is
    /// parallelized), as text: what a checkpoint's fingerprint holds of them.
    std::string estimatorText() const;
};

}  // namespace spbpm
