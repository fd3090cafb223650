// Stochastic progressive backward photon mapping on T threads, arranged as one
// of the paper's three parallelization methods (parallel/parallel_method.h).
// Each synchronous group runs the method's four steps (synchronous_group.h);
// this class makes the groups, gives them their pixels, runs them through a
// phase of iterations and gathers what they rendered.
#pragma once
#include <memory>
#include <optional>
#include <vector>
#include "integrators/common/integrator.h"
#include "integrators/spbpm/phase_mix.h"
#include "integrators/spbpm/spbpm_settings.h"
#include "integrators/spbpm/synchronous_group.h"
#include "integrators/spbpm/technique_budget.h"
#include "parallel/map_sharing.h"
#include "parallel/parallel_method.h"

namespace spbpm {

class SpbpmIntegrator final : public Integrator {
public:
    /// continuePaths: spbpm-mis (SpbpmSettings::continuePaths).
    SpbpmIntegrator(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm, int threads,
                    bool continuePaths);
    /// w_i of the film's bias model for iteration i: r_i / r_1, the radius's
    /// shrinking (radius_schedule.h).
    static FilmAccumulator::BiasWeight biasWeight(const SpbpmSettings& spbpm);
    void render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) override;
    int iterationsPerRound() const override { return method_ == ParallelMethod::Async ? layout_.groups : 1; }
    ParallelLayout layout() const override { return layout_; }
    std::optional<TechniqueMix> techniqueMix(int64_t index) const override;

private:
    void assignMasks(int64_t phase);
    /// Runs body(g) for every group g, each in a thread of its own (the calling
    /// thread, with one group), and gathers their counts and times.
    template <typename Body>
    void runGroups(Body&& body, RayCounts& counts, TimeSplit& time);

    const Scene& scene_;
    const TraceSettings& trace_;
    const SpbpmSettings spbpm_;  // the render's, continuePaths set
    const PhaseMix phaseMix_;  // before the groups, which read it
    const TechniqueBudget budget_;  // likewise
    const ParallelMethod method_;
    const int threads_;
    ParallelLayout layout_;
    std::vector<std::unique_ptr<SynchronousGroup>> groups_;
    std::optional<MapSharing> sharing_;  // semisync with more than one group
    std::vector<MapSet*> mapSets_;        // every group's map sets, in slot order, for sharing
    std::vector<FilmAccumulator> privateFilms_;  // async: one per group
};

}  // namespace spbpm
