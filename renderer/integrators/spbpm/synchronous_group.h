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
#pragma once
#include <tbb/task_arena.h>
#include <span>
#include <vector>
#include "integrators/common/film_accumulator.h"
#include "integrators/spbpm/forward_pass.h"
#include "integrators/spbpm/photon_maps.h"
#include "parallel/map_sharing.h"

namespace spbpm {

class SynchronousGroup {
public:
    SynchronousGroup(const Scene& scene, const RenderSettings& settings, int id, int threads);

    PhotonMaps& maps() { return maps_; }
    /// Makes the group share maps through `sharing`: it opens and closes its own,
    /// and processes its forward rays against every other group's open maps too
    /// (allMaps[g] are group g's maps, indexed like sharing's counters).
    void share(MapSharing& sharing, std::span<PhotonMaps* const> allMaps);
    /// The pixels the group covers from now on, and the most backward photons it
    /// may hold at once: an iteration over more pixels than that traces them in
    /// chunks, each with its own maps and forward rays.
    void assign(std::vector<uint32_t> pixels, uint64_t photonBudget);

    /// Renders iteration `index` (global, 0-based) over the group's pixels into film.
    void iterate(int64_t index, FilmAccumulator& film);

    /// The counts and step times since the last take.
    RayCounts takeCounts() { return std::exchange(counts_, {}); }
    TimeSplit takeTime() { return std::exchange(time_, {}); }

private:
    struct ForwardWorker;
    void iterateChunk(int64_t index, std::span<const uint32_t> pixels, uint64_t& nextForwardRay, FilmAccumulator& film);
    uint64_t traceForwardRays(int64_t index, uint64_t first, uint64_t quota);
    void traceBlock(int64_t index, uint64_t begin, uint64_t end, ForwardWorker& worker) const;
    void formImage(int64_t index, std::span<const uint32_t> pixels, std::vector<Rgb>& L, FilmAccumulator& film);

    const Scene& scene_;
    const RenderSettings& settings_;
    const int id_, threads_;
    tbb::task_arena arena_;
    BackwardPass backward_;
    ForwardPass forward_;
    PhotonMaps maps_;
    MapSharing* sharing_ = nullptr;  // null: the maps are private
    std::span<PhotonMaps* const> allMaps_;
    std::vector<uint32_t> pixels_;
    size_t chunks_ = 1;
    RayCounts counts_;
    TimeSplit time_;
};

}  // namespace spbpm
