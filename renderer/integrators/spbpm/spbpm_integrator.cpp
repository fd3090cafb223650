#include "integrators/spbpm/spbpm_integrator.h"
#include <cmath>
#include <exception>
#include <numeric>
#include <thread>
#include "core/timer.h"
#include "integrators/spbpm/radius_schedule.h"
#include "parallel/pixel_masks.h"

namespace spbpm {
namespace {

/// The masks' random stream, apart from every pixel and forward-ray stream.
constexpr uint64_t kMaskStream = ~uint64_t(0) >> 1;

std::vector<uint32_t> everyPixel(const Film& film) {
    std::vector<uint32_t> pixels(size_t(film.pixelCount()));
    std::iota(pixels.begin(), pixels.end(), 0u);
    return pixels;
}

}  // namespace

FilmAccumulator::BiasWeight SpbpmIntegrator::biasWeight(const SpbpmSettings& spbpm) { return radiusBiasWeight(spbpm.alpha); }

namespace {

SpbpmSettings withContinuePaths(SpbpmSettings s, bool continuePaths) {
    s.continuePaths = continuePaths;
    return s;
}

}  // namespace

SpbpmIntegrator::SpbpmIntegrator(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm, int threads,
                                 bool continuePaths)
    : scene_(scene), trace_(trace), spbpm_(withContinuePaths(spbpm, continuePaths)),
      phaseMix_(PhaseMix::ofRender(scene, trace, spbpm_)), budget_(TechniqueBudget::ofRender(scene, trace, spbpm_)),
      method_(spbpm.method),
      threads_(threads),
      layout_(arrangeThreads(method_, threads, spbpm.groups, spbpm.photonBudget, uint64_t(scene.film.pixelCount()))) {
    const int K = layout_.groups;
    const bool sharing = method_ == ParallelMethod::SemiSync && K > 1;  // one group alone has nobody to share with
    const int mapSets = sharing && spbpm.mapSharing == MapSharingOrder::Overlapped ? 2 : 1;
    for (int g = 0; g < K; ++g)
        groups_.push_back(std::make_unique<SynchronousGroup>(scene, trace, spbpm_, phaseMix_, budget_, g, threadsOfGroup(g, threads, K),
                                                           mapSets));
    switch (method_) {
        case ParallelMethod::Sync: groups_[0]->assign(everyPixel(scene.film), layout_.photonBudget); break;
        case ParallelMethod::Async:
            // Every thread renders the whole image with private memory: its own
            // film, and maps of a T-th of the budget.
            for (auto& group : groups_) group->assign(everyPixel(scene.film), std::max<uint64_t>(1, layout_.photonBudget / K));
            privateFilms_.assign(size_t(K), FilmAccumulator(scene.film.width, scene.film.height, biasWeight(spbpm), trace.slice));
            break;
        case ParallelMethod::SemiSync:
            if (!sharing) break;
            sharing_.emplace(K, mapSets);
            layout_.mapSharing = spbpm.mapSharing;
            for (auto& group : groups_)  // slot order: set m of group g is slot g * mapSets + m
                for (int m = 0; m < mapSets; ++m) mapSets_.push_back(&group->mapSet(m));
            for (auto& group : groups_) group->share(*sharing_, mapSets_);
            break;
    }
}

std::optional<TechniqueMix> SpbpmIntegrator::techniqueMix(int64_t index) const {
    if (!spbpm_.continuePaths) return std::nullopt;
    return budget_.mix(index);
}

/// New masks for every group at every synchronization, each with the share of
/// the photon budget its pixels need.
void SpbpmIntegrator::assignMasks(int64_t phase) {
    Rng rng = rngFor(trace_.seed, phase, kMaskStream);
    auto masks = makePixelMasks(scene_.film.width, scene_.film.height, layout_.groups, rng);
    const double share = double(layout_.photonBudget) / double(scene_.film.pixelCount());
    for (size_t g = 0; g < masks.size(); ++g) {
        auto budget = std::max<uint64_t>(1, uint64_t(std::ceil(share * double(masks[g].size()))));
        groups_[g]->assign(std::move(masks[g]), budget);
    }
}

void SpbpmIntegrator::render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) {
    const int K = layout_.groups;
    const IterationSlice& slice = film.slice();
    if (method_ == ParallelMethod::SemiSync) assignMasks(slice.global(first));
    if (method_ == ParallelMethod::Async) {
        // Thread g renders iterations first + g, first + g + T, ...: the radii
        // shrink with the global iteration index, as in one long run.
        runGroups([&](int g) {
            for (int64_t i = first + g; i < first + count; i += K)
                groups_[g]->iterate(slice.global(i), privateFilms_[size_t(g)]);
            groups_[g]->finishPhase(privateFilms_[size_t(g)]);
        }, counts, time);
        for (FilmAccumulator& f : privateFilms_) {  // the main thread gathers the results
            film.merge(f);
            f.clear();
        }
    } else {
        // Every group renders every iteration of the phase over its own pixels,
        // then helps the others until all are done.
        std::atomic<int> working{K};
        runGroups([&](int g) {
            for (int64_t i = first; i < first + count; ++i) groups_[g]->iterate(slice.global(i), film);
            groups_[g]->finishPhase(film);
            working.fetch_sub(1, std::memory_order_release);
            groups_[g]->helpOthers(working);
        }, counts, time);
    }
    film.completeIterations(count);
}

template <typename Body>
void SpbpmIntegrator::runGroups(Body&& body, RayCounts& counts, TimeSplit& time) {
    Timer wall;
    if (groups_.size() == 1) {
        body(0);
    } else {
        // A group that fails hands its exception to the main thread, which
        // rethrows it once every group has stopped.
        std::vector<std::exception_ptr> failures(groups_.size());
        std::vector<std::thread> threads;
        for (int g = 0; g < int(groups_.size()); ++g)
            threads.emplace_back([&, g] {
                try {
                    body(g);
                } catch (...) {
                    failures[size_t(g)] = std::current_exception();
                }
            });
        for (std::thread& t : threads) t.join();
        for (const std::exception_ptr& f : failures)
            if (f) std::rethrow_exception(f);
    }
    const double seconds = wall.seconds(), share = 1.0 / double(groups_.size());
    for (auto& group : groups_) {
        counts += group->takeCounts();
        TimeSplit t = group->takeTime();
        t.waiting = std::max(0.0, seconds - t.busy());
        time += t.scaled(share);
    }
}

}  // namespace spbpm
