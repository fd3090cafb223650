// spbpm-mis's efficiency-aware budget: how many forward rays each iteration
// traces (n per pixel; 0 is the path tracer) and how often its backward paths go
// on beyond the vertex after their photons (q; 0 is SPBPM's estimator). The MIS
// weights give a partition of unity for every (n, q), so any choice is unbiased;
// the best is the one of least variance times cost (Grittmann et al. 2022,
// "Efficiency-aware multiple importance sampling for bidirectional rendering").
//
// A pilot measures both on the scene itself: for each of a few configurations
// (n, q), at the first radius, the relative variance of one iteration in the
// spec's accuracy metric,
//   V = (1/P) sum_p (x_p - x'_p)^2 / 2 / (Y_p^2 + eps^2),   eps = 0.01 mean Y,
// from two independent iterations x, x' (Y: the pilot's mean image), and the
// iteration's cost, in units of one backward ray, from its counts (kCost*; no
// clock, so the choice is the same on every run). A merge's statistics depend on
// the product A N of its kernel's area and the forward rays (its variance goes
// as 1 / (A N), its weight against the paths as A N), so iteration i, whose
// kernels have shrunk to f_i = r_i^2 / r_1^2, behaves as the pilot with
// n f_i forward rays per pixel; its cost is that of n rays. Each iteration
// takes the (n, q) of least V(n f_i, q) * cost(n, q): as the radii shrink the
// merges lose weight and the budget moves towards the paths.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>
#include "integrators/common/render_stats.h"
#include "integrators/common/trace_settings.h"
#include "integrators/spbpm/spbpm_settings.h"
#include "scene/scene.h"

namespace spbpm {

/// What the pilot measured of one configuration (per pixel of the film, at the
/// first radius).
struct PilotConfig {
    TechniqueMix mix;          // forwardRaysPerPixel 0: the path tracer
    double variance = 0;       // V above
    double backwardCost = 0;   // per pixel: the backward path, its photon and its map entry
    double rayCost = 0;        // per forward ray: its segments and beam queries
    double depositCost = 0;    // per forward ray: its deposits, which shrink with the kernels (f_i)
};

class TechniqueBudget {
public:
    /// The same mix in every iteration.
    static TechniqueBudget fixed(TechniqueMix mix);
    /// A mix per iteration from a pilot's configurations (the path tracer's
    /// first); alpha is the radius schedule's.
    static TechniqueBudget fromPilot(std::vector<PilotConfig> pilot, double alpha);
    /// What the settings ask for: spbpm-mis with technique_budget auto runs the
    /// pilot (when any effect needs forward rays); otherwise the settings' n and q.
    static TechniqueBudget ofRender(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm);

    /// The mix of iteration `index` (from 0).
    TechniqueMix mix(int64_t index) const;
    /// The configurations it chooses from, when a pilot ran.
    const std::vector<PilotConfig>& pilot() const { return pilot_; }

private:
    /// V(m, q) at the first radius, m forward rays per pixel, interpolated from the pilot.
    double variance(double m, double continuation) const;

    TechniqueMix fixed_;
    std::vector<PilotConfig> pilot_;
    double alpha_ = 2.0 / 3.0;
};

/// The pilot: two iterations of each configuration over at most 16384 pixels.
std::vector<PilotConfig> measureTechniques(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm);

}  // namespace spbpm
