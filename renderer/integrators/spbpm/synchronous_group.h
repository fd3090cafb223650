// A synchronous group: M threads that run the paper's four steps of an
// iteration together over the group's pixels, with the group's own backward
// photon maps. The thread that calls iterate() is the group's main thread: it
// runs the steps one after another, each spread over the group's M threads.
//
// The three parallelization methods are three arrangements of such groups
// (SpbpmIntegrator): synchronous, one group of every thread over the whole
// image; asynchronous, one group per thread, each over the whole image with its
// share of the photon budget, sharing nothing; semi-synchronous, K groups over
// disjoint pixel masks that share their maps while they trace forward rays.
//
// Semi-synchronous groups share in one of two ways (render.map_sharing):
//   paper       the paper's algorithm: open the maps, trace the quota, close
//               them (tracing more rays against them alone while others still
//               hold them), form the image; the maps are closed while the group
//               traces its backward paths.
//   overlapped  the maps of one iteration stay open, for the other groups' rays,
//               while the group traces its next backward paths and builds its
//               next maps; once those are open it retires the previous ones
//               (nobody gains them any more), traces its quota, closes the
//               previous maps (at once, usually: their holders have left) and
//               forms their image. A group's maps are open nearly all the time,
//               so nearly every forward ray meets every photon of the iteration,
//               for twice the maps in memory.
#pragma once
#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>
#include <atomic>
#include <memory>
#include <optional>
#include <span>
#include <vector>
#include "film/film_accumulator.h"
#include "integrators/spbpm/forward_pass.h"
#include "integrators/spbpm/map_set.h"
#include "integrators/spbpm/phase_mix.h"
#include "integrators/spbpm/technique_budget.h"
#include "parallel/map_sharing.h"

namespace spbpm {

class SynchronousGroup {
public:
    /// mapSets: how many map sets the group has: 1, or 2 for overlapped sharing.
    SynchronousGroup(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm, const PhaseMix& phaseMix,
                     const TechniqueBudget& budget, int id, int threads, int mapSets);

    MapSet& mapSet(int set) { return *mapSets_[size_t(set)]; }
    /// Makes the group share maps through `sharing` (overlapped with two map    /// maps): it opens and closes its own, and processes its forward rays against
    /// every other group's open maps too (allMapSets[s]: the maps of slot s).
    void share(MapSharing& sharing, std::span<MapSet* const> allMapSets);
    /// The pixels the group covers from now on, and the most backward photons it
    /// may hold in one map set: an iteration over more pixels than that traces
    /// them in chunks, each with its own maps and forward rays.
    void assign(std::vector<uint32_t> pixels, uint64_t photonBudget);

    /// Renders iteration `index` (global, 0-based) over the group's pixels into film.
    void iterate(int64_t index, FilmAccumulator& film);
    /// Closes the maps still open and forms their image: the end of a phase.
    void finishPhase(FilmAccumulator& film);
    /// Overlapped sharing: until `working` (the groups not yet done with the
    /// phase) drops to 0, traces forward rays for the other groups' open maps, so
    /// that a group done early helps the others instead of idling at the
    /// synchronization.
    void helpOthers(const std::atomic<int>& working);

    /// The counts and step times since the last take.
    RayCounts takeCounts() { return std::exchange(counts_, {}); }
    TimeSplit takeTime() { return std::exchange(time_, {}); }

private:
    /// What each thread of the group keeps while it traces forward rays.
    struct ForwardWorker {
        ForwardBatch batch;
        std::vector<int> held;  // the other groups' maps this thread holds for its current block
        RayCounts counts;
        double tracing = 0;
        DepositTime deposits;
    };
    /// A chunk whose maps are still open: its image is formed once they close.
    struct OpenChunk {
        int64_t index;
        std::span<const uint32_t> pixels;
        std::vector<ComponentRgb> direct;  // Le_seen + Ld of its pixels
        int set;
        uint64_t nextForwardRay;  // forward-ray streams of the iteration not used yet
    };

    void iterateChunk(int64_t index, std::span<const uint32_t> pixels, uint64_t& nextForwardRay, FilmAccumulator& film);
    void traceQuota(int64_t index, uint64_t first, uint64_t quota, int set);
    uint64_t closeMaps(int64_t index, uint64_t next, int set);
    void traceBlock(int64_t index, uint64_t begin, uint64_t end, ForwardWorker& worker) const;
    void processHeldAndRelease(ForwardWorker& worker);
    template <typename Step>
    void forwardStep(Step&& step);
    uint64_t closeAndFormImage(OpenChunk& chunk, int64_t index, uint64_t next, FilmAccumulator& film);
    void formImage(OpenChunk& chunk, FilmAccumulator& film);
    int slot(int set) const { return sharing_->slot(id_, set); }

    const TraceSettings& trace_;
    const SpbpmSettings& spbpm_;
    const PhaseMix& phaseMix_;
    const TechniqueBudget& budget_;
    const int id_, threads_;
    tbb::task_arena arena_;
    BackwardPass backward_;
    ForwardPass forward_;
    std::vector<std::unique_ptr<MapSet>> mapSets_;
    MapSharing* sharing_ = nullptr;  // null: the maps are private
    std::span<MapSet* const> allMapSets_;
    bool overlapped_ = false;
    std::optional<OpenChunk> open_;  // overlapped: the chunk whose maps are open now
    int64_t lastIndex_ = 0;          // the last iteration rendered, and its first
    uint64_t lastUnusedRay_ = 0;     // forward-ray stream not used yet, for helpOthers
    tbb::enumerable_thread_specific<ForwardWorker> workers_;
    std::vector<uint32_t> pixels_;
    size_t chunks_ = 1;
    const int64_t filmPixels_;
    RayCounts counts_;
    TimeSplit time_;
};

}  // namespace spbpm
