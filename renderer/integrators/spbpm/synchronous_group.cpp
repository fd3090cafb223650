#include "integrators/spbpm/synchronous_group.h"
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <thread>
#include "core/warp.h"
#include "core/timer.h"
#include "integrators/spbpm/radius_schedule.h"

namespace spbpm {
namespace {

constexpr uint64_t kForwardBlock = 1024;  // forward rays per task: traced, then deposited as one batch
constexpr uint64_t kCloseBlock = 256;     // forward rays per thread between two attempts to close

}  // namespace

SynchronousGroup::SynchronousGroup(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm,
                                   const PhaseMix& phaseMix, const TechniqueBudget& budget, int id, int threads,
                                   int mapSets)
    : trace_(trace), spbpm_(spbpm), phaseMix_(phaseMix), budget_(budget), id_(id), threads_(threads), arena_(threads, 1), backward_(scene, trace, spbpm),
      forward_(scene, trace, spbpm.continuePaths), filmPixels_(scene.film.pixelCount()) {
    for (int m = 0; m < mapSets; ++m) mapSets_.push_back(std::make_unique<MapSet>(scene));
}

void SynchronousGroup::share(MapSharing& sharing, std::span<MapSet* const> allMapSets) {
    sharing_ = &sharing;
    allMapSets_ = allMapSets;
    overlapped_ = mapSets_.size() == 2;
}

void SynchronousGroup::assign(std::vector<uint32_t> pixels, uint64_t photonBudget) {
    pixels_ = std::move(pixels);
    chunks_ = std::max<size_t>(1, (pixels_.size() + photonBudget - 1) / std::max<uint64_t>(photonBudget, 1));
}

void SynchronousGroup::iterate(int64_t index, FilmAccumulator& film) {
    arena_.execute([&] {
        uint64_t nextForwardRay = 0;  // the rays of every chunk draw from distinct streams
        const size_t n = pixels_.size();
        for (size_t c = 0; c < chunks_; ++c) {
            size_t begin = c * n / chunks_, end = (c + 1) * n / chunks_;
            iterateChunk(index, std::span(pixels_).subspan(begin, end - begin), nextForwardRay, film);
        }
        lastIndex_ = index;
        lastUnusedRay_ = nextForwardRay;
    });
}

void SynchronousGroup::iterateChunk(int64_t index, std::span<const uint32_t> pixels, uint64_t& nextForwardRay,
                                    FilmAccumulator& film) {
    Timer timer;

    // 1. Backward paths: direct light, and the backward photons. Every method
    // plans the rays of a film's worth of pixels for each map set of a chunk
    // (semisync's groups share theirs): spbpm-mis's weights use this number,
    // fixed by the iteration, never the count that sharing happens to bring.
    const TechniqueMix mix = budget_.mix(index);
    const double plannedForwardRays = mix.forwardRaysPerPixel * double(filmPixels_) / double(chunks_);
    BackwardPass::Result backward = backward_.trace(pixels, index, radiusSquaredFactor(index + 1, spbpm_.alpha),
                                                    {phaseMix_.shares(index)}, {plannedForwardRays, mix.continuation}, counts_);
    time_.backward += timer.seconds();
    timer.reset();

    // 2. The backward photon maps and their acceleration structures, in the set
    // of maps not still open from the previous chunk.
    const int set = open_ ? 1 - open_->set : 0;
    mapSets_[size_t(set)]->build(backward);
    time_.mapBuild += timer.seconds();

    // 3. Forward rays from the lights, depositing into the maps. Overlapped:
    // retire the previous maps first, so that no ray is processed against two
    // maps of this group (two estimates of one pixel stay independent).
    if (open_) sharing_->retire(slot(open_->set));
    if (sharing_) sharing_->open(slot(set));
    // (None when no effect asked for is carried by forward rays.)
    const auto quota = trace_.effects.needsForwardRays()
                           ? uint64_t(std::ceil(mix.forwardRaysPerPixel * double(pixels.size())))
                           : 0;
    traceQuota(index, nextForwardRay, quota, set);
    nextForwardRay += quota;

    // 4. Image forming, from closed maps: overlapped, those of the previous
    // chunk, while this chunk's stay open; otherwise this chunk's own.
    if (open_) {
        nextForwardRay = closeAndFormImage(*open_, index, nextForwardRay, film);
        open_.reset();
    }
    OpenChunk chunk{index, pixels, std::move(backward.direct), set, nextForwardRay};
    if (overlapped_) open_ = std::move(chunk);
    else nextForwardRay = closeAndFormImage(chunk, index, nextForwardRay, film);
}

void SynchronousGroup::finishPhase(FilmAccumulator& film) {
    if (!open_) return;
    arena_.execute([&] { lastUnusedRay_ = closeAndFormImage(*open_, open_->index, open_->nextForwardRay, film); });
    open_.reset();
}

/// The rays are processed against other groups' maps only (ours are closed),
/// each block against those open when it starts; a block that finds none open
/// yields its core, since the groups it waits for are tracing backward paths.
/// Overlapped sharing only: there an owner closes only retired maps, which
/// helpers cannot gain, so helping never keeps an owner from closing. (In the
/// paper's order a helper could hold the maps of an owner waiting to close
/// again and again; there a group stops using other maps after its quota.)
void SynchronousGroup::helpOthers(const std::atomic<int>& working) {
    if (!overlapped_ || !trace_.effects.needsForwardRays()) return;
    arena_.execute([&] {
        forwardStep([&] {
            while (working.load(std::memory_order_acquire) > 0) {
                const uint64_t n = kCloseBlock * uint64_t(threads_), first = lastUnusedRay_;
                lastUnusedRay_ += n;
                tbb::parallel_for(tbb::blocked_range<uint64_t>(first, first + n, kCloseBlock),
                                  [&](const tbb::blocked_range<uint64_t>& r) {
                                      ForwardWorker& w = workers_.local();
                                      sharing_->acquireOpen(id_, w.held);
                                      if (w.held.empty()) return std::this_thread::yield();
                                      traceBlock(lastIndex_, r.begin(), r.end(), w);
                                      w.counts.helpRays += w.batch.rays;
                                      processHeldAndRelease(w);
                                  });
            }
        });
    });
}

/// Closes a chunk's maps, tracing rays of iteration `index` from `next` on while
/// they are held, and forms the chunk's image. Returns the next ray unused.
uint64_t SynchronousGroup::closeAndFormImage(OpenChunk& chunk, int64_t index, uint64_t next, FilmAccumulator& film) {
    if (overlapped_) sharing_->retire(slot(chunk.set));
    next = closeMaps(index, next, chunk.set);
    formImage(chunk, film);
    return next;
}

/// The quota, each block of rays processed against our maps and against every
/// other group's maps open when the block starts: decided before the block is
/// traced, so which maps see a ray never depends on what the ray does.
void SynchronousGroup::traceQuota(int64_t index, uint64_t first, uint64_t quota, int set) {
    const int maxDepth = trace_.maxDepth;
    MapSet& own = *mapSets_[size_t(set)];
    forwardStep([&] {
        tbb::parallel_for(tbb::blocked_range<uint64_t>(first, first + quota, kForwardBlock),
                          [&](const tbb::blocked_range<uint64_t>& r) {
                              ForwardWorker& w = workers_.local();
                              if (sharing_) sharing_->acquireOpen(id_, w.held);
                              traceBlock(index, r.begin(), r.end(), w);
                              own.process(w.batch, maxDepth, w.counts, w.deposits);
                              if (sharing_) processHeldAndRelease(w);
                          });
    });
}

/// Closes our maps (compare-and-swap 1 -> 0); while others still hold them,
/// traces more rays against them alone, no longer against other groups' maps,
/// so that nobody waits on anybody. Returns the first forward-ray index unused.
uint64_t SynchronousGroup::closeMaps(int64_t index, uint64_t next, int set) {
    if (!sharing_) return next;
    const int maxDepth = trace_.maxDepth;
    MapSet& own = *mapSets_[size_t(set)];
    forwardStep([&] {
        while (!sharing_->tryClose(slot(set))) {
            const uint64_t n = kCloseBlock * uint64_t(threads_);
            tbb::parallel_for(tbb::blocked_range<uint64_t>(next, next + n, kCloseBlock),
                              [&](const tbb::blocked_range<uint64_t>& r) {
                                  ForwardWorker& w = workers_.local();
                                  traceBlock(index, r.begin(), r.end(), w);
                                  own.process(w.batch, maxDepth, w.counts, w.deposits);
                                  w.counts.closeWaitRays += w.batch.rays;
                              });
            next += n;
        }
    });
    return next;
}

/// Processes the worker's batch against the other groups' maps it holds, then
/// releases them.
void SynchronousGroup::processHeldAndRelease(ForwardWorker& w) {
    for (int s : w.held) allMapSets_[size_t(s)]->process(w.batch, trace_.maxDepth, w.counts, w.deposits);
    w.counts.sharedProcessings += w.held.size() * w.batch.rays;
    sharing_->releaseAll(w.held);
}

void SynchronousGroup::traceBlock(int64_t index, uint64_t begin, uint64_t end, ForwardWorker& w) const {
    Timer timer;
    forward_.traceBatch(index, id_, begin, end, w.batch, w.counts);
    w.tracing += timer.seconds();
}

/// Runs a part of step 3 and books its wall time, split between tracing and
/// depositing by the thread time each took.
template <typename Step>
void SynchronousGroup::forwardStep(Step&& step) {
    Timer timer;
    step();
    double tracing = 0, surface = 0, volume = 0;
    for (ForwardWorker& w : workers_) {
        counts_ += std::exchange(w.counts, {});
        tracing += std::exchange(w.tracing, 0);
        surface += std::exchange(w.deposits.surface, 0);
        volume += std::exchange(w.deposits.volume, 0);
    }
    double wall = timer.seconds() / std::max(tracing + surface + volume, 1e-30);
    time_.forward += wall * tracing;
    time_.deposits += wall * surface;
    time_.volumeDeposits += wall * volume;
}

/// L = Le_seen + Ld + Lphot for each traced pixel, L holding Le_seen + Ld.
void SynchronousGroup::formImage(OpenChunk& chunk, FilmAccumulator& film) {
    Timer timer;
    std::vector<ComponentRgb>& L = chunk.direct;
    counts_.mergedLight += mapSets_[size_t(chunk.set)]->addMergedLight(L);
    tbb::enumerable_thread_specific<uint64_t> rejected(0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, chunk.pixels.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (!L[i].total().isFinite()) {  // no NaN or Inf reaches a pixel
                ++rejected.local();
                L[i] = {};
            }
            film.add(chunk.pixels[i], chunk.index, L[i]);
        }
    });
    for (uint64_t r : rejected) counts_.rejectedSamples += r;
    time_.imageForming += timer.seconds();
}

}  // namespace spbpm
