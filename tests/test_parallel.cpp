// The three parallelization methods: the semi-synchronous pixel masks, the
// map-sharing protocol under stress (std::thread only, so that it also runs
// under ThreadSanitizer: Debian's TBB is not instrumented), and the methods'
// images against each other and against the path tracer.
#include <catch2/catch.hpp>
#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>
#include "integrators/render_loop.h"
#include "integrators/spbpm/surface_photon_map.h"
#include "film/accuracy.h"
#include "parallel/map_sharing.h"
#include "parallel/parallel_method.h"
#include "parallel/pixel_masks.h"
#include "render_check.h"

using namespace spbpm;

TEST_CASE("pixel masks: disjoint, covering every pixel, equal shares of a tiled 32x32 pattern", "[parallel]") {
    const int w = 100, h = 70;
    for (int groups : {1, 2, 3, 8, 1024}) {
        Rng rng(3, uint64_t(groups));
        auto masks = makePixelMasks(w, h, groups, rng);
        REQUIRE(int(masks.size()) == groups);
        std::vector<int> owner(size_t(w) * h, -1);
        for (int g = 0; g < groups; ++g)
            for (uint32_t p : masks[size_t(g)]) {
                REQUIRE(owner[p] == -1);  // disjoint
                owner[p] = g;
            }
        for (int o : owner) REQUIRE(o >= 0);  // covering
        for (int y = 0; y + 32 < h; ++y)      // tiled
            for (int x = 0; x + 32 < w; ++x) {
                REQUIRE(owner[size_t(y) * w + x] == owner[size_t(y) * w + x + 32]);
                REQUIRE(owner[size_t(y) * w + x] == owner[size_t(y + 32) * w + x]);
            }
        // each group owns 1024 / K pattern pixels, give or take one
        std::vector<int> cells(size_t(groups), 0);
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) ++cells[size_t(owner[size_t(y) * w + x])];
        for (int c : cells) CHECK(std::abs(c - 1024 / groups) <= 1);
    }
    // new masks at each synchronization
    Rng a(1, 0), b(1, 1);
    CHECK(makePixelMasks(w, h, 4, a) != makePixelMasks(w, h, 4, b));
}

TEST_CASE("parallel layouts: groups, threads and photon budget of each method", "[parallel]") {
    ParallelLayout sync = arrangeThreads(ParallelMethod::Sync, 8, 4, 0, 1000);
    CHECK((sync.groups == 1 && sync.threadsPerGroup == 8 && sync.photonBudget == 1000));
    ParallelLayout async = arrangeThreads(ParallelMethod::Async, 8, 4, 500, 1000);
    CHECK((async.groups == 8 && async.threadsPerGroup == 1 && async.photonBudget == 500));
    ParallelLayout semi = arrangeThreads(ParallelMethod::SemiSync, 8, 0, 0, 1000);
    CHECK((semi.groups == 8 && semi.threadsPerGroup == 1));
    CHECK(arrangeThreads(ParallelMethod::SemiSync, 8, 3, 0, 1000).threadsPerGroup == 2);
    CHECK(threadsOfGroup(0, 8, 3) + threadsOfGroup(1, 8, 3) + threadsOfGroup(2, 8, 3) == 8);
    CHECK_THROWS_WITH(arrangeThreads(ParallelMethod::SemiSync, 2, 8, 0, 1000),
                      Catch::Contains("8 groups need at least as many threads, got 2"));
}

namespace {

/// A group's maps in the stress test: a payload that is freed and reallocated at
/// every rebuild (so that a thread touching it while rebuilt is a use after
/// free or a data race), sums every processed batch adds to, and N. Each batch
/// also deposits into a real backward photon map (one photon, built once, before
/// the threads start: its build runs on TBB, which ThreadSanitizer cannot see).
struct StressMaps {
    static constexpr int kCells = 4;
    std::unique_ptr<std::atomic<uint64_t>[]> cells;  // reallocated by the owner only
    std::atomic<uint64_t> rays{0};                   // N: rays processed against these maps
    std::atomic<int> holders{0};                     // other threads inside the maps now
    uint64_t generation = 0;                         // written by the owner while closed
    SurfacePhotonMap real;                          // every ray deposits flux 1 into its photon

    void rebuild() {
        cells.reset(new std::atomic<uint64_t>[kCells]);
        for (int c = 0; c < kCells; ++c) cells[c].store(0, std::memory_order_relaxed);
        rays.store(0, std::memory_order_relaxed);
        ++generation;
    }
    /// A batch of rays, each depositing one unit into every cell and into the real photon.
    void process(uint64_t batch) {
        static const std::vector<ForwardHit> hits(8, ForwardHit{Vec3(0), Vec3(0, 0, 1), Vec3(0, 0, 1), Rgb(1), 2});
        for (int c = 0; c < kCells; ++c) cells[c].fetch_add(batch, std::memory_order_relaxed);
        RayCounts counts;
        real.deposit(std::span(hits).first(batch), 64, counts);
        rays.fetch_add(batch, std::memory_order_relaxed);
    }
};

BackwardPhoton photonAtOrigin() {
    BackwardPhoton ph;
    ph.ng = ph.ns = Vec3(0, 0, 1);
    ph.beta = ph.f = Rgb(1);
    ph.radius2 = 1;
    ph.segments = 1;
    return ph;
}

/// K owner threads, each rebuilding, opening, sharing and closing its maps
/// thousands of times: with one set of maps per group (the paper's order: open,
/// quota, close) or two (overlapped: build the next set while the previous one
/// stays open, retire the previous, open the next, quota, close the previous).
void stressMapSharing(int mapSets) {
    constexpr int kGroups = 8, kIterations = 2000, kQuota = 6;
    const uint64_t kBatch = 3;
    MapSharing sharing(kGroups, mapSets);
    std::vector<StressMaps> maps(size_t(sharing.slots()));
    for (StressMaps& m : maps) m.real.build({photonAtOrigin()});
    std::vector<std::atomic<uint64_t>> processedBy(maps.size());  // N summed over every generation of slot s
    std::atomic<uint64_t> traced{0}, processed{0}, rebuiltWhileHeld{0}, changedWhileHeld{0}, sumMismatches{0};
    std::atomic<uint64_t> sharedBatches{0}, twoSetsOfOneGroup{0};

    auto group = [&](int self) {
        std::vector<int> held;
        uint64_t myTraced = 0;
        auto closeAndCheck = [&](int s) {
            while (!sharing.tryClose(s)) {  // ours alone until nobody holds them
                maps[size_t(s)].process(kBatch);
                myTraced += kBatch;
                std::this_thread::yield();  // (tracing rays takes time: let a holder on this core go on)
            }
            // closed: every deposit is in, and each cell saw every ray counted in N
            const uint64_t n = maps[size_t(s)].rays.load(std::memory_order_relaxed);
            for (int c = 0; c < StressMaps::kCells; ++c)
                if (maps[size_t(s)].cells[c].load(std::memory_order_relaxed) != n) ++sumMismatches;
            processed += n;
            processedBy[size_t(s)] += n;
        };
        int previous = -1;  // overlapped: the slot still open from the previous iteration
        for (int it = 0; it < kIterations; ++it) {
            const int s = sharing.slot(self, it % mapSets);
            StressMaps& own = maps[size_t(s)];
            if (sharing.activeThreads(s) != 0 || own.holders.load() != 0) ++rebuiltWhileHeld;
            own.rebuild();
            if (previous >= 0) sharing.retire(previous);
            sharing.open(s);
            for (int q = 0; q < kQuota; ++q) {  // the quota, against ours and every open map
                sharing.acquireOpen(self, held);
                std::vector<int> groups;
                for (int h : held) groups.push_back(h / mapSets);
                std::sort(groups.begin(), groups.end());
                if (std::adjacent_find(groups.begin(), groups.end()) != groups.end()) ++twoSetsOfOneGroup;
                for (int h : held) maps[size_t(h)].holders.fetch_add(1);
                std::vector<uint64_t> generations;
                for (int h : held) generations.push_back(maps[size_t(h)].generation);
                own.process(kBatch);
                for (int h : held) maps[size_t(h)].process(kBatch);
                myTraced += kBatch;
                sharedBatches += held.size();
                std::this_thread::yield();  // hold the others' maps a while
                for (size_t k = 0; k < held.size(); ++k)
                    if (maps[size_t(held[k])].generation != generations[k]) ++changedWhileHeld;
                for (int h : held) maps[size_t(h)].holders.fetch_sub(1);
                sharing.releaseAll(held);
            }
            if (mapSets == 1) {
                closeAndCheck(s);
            } else {
                if (previous >= 0) closeAndCheck(previous);
                previous = s;
            }
        }
        if (previous >= 0) {
            sharing.retire(previous);
            closeAndCheck(previous);
        }
        traced += myTraced;
    };
    std::vector<std::thread> threads;
    for (int g = 0; g < kGroups; ++g) threads.emplace_back(group, g);
    for (auto& t : threads) t.join();

    CHECK(rebuiltWhileHeld == 0);
    CHECK(changedWhileHeld == 0);
    CHECK(sumMismatches == 0);
    CHECK(twoSetsOfOneGroup == 0);
    // every ray processed against a map was counted in that map's N exactly once:
    // the N of all closed maps add up to each ray once per map it was processed against
    CHECK(processed == traced + kBatch * sharedBatches);
    for (int s = 0; s < sharing.slots(); ++s) {
        CHECK(sharing.activeThreads(s) == 0);
        CHECK(maps[size_t(s)].real.flux(0, LightComponent::Indirect).r == Approx(double(processedBy[size_t(s)])));  // no atomic add lost
    }
    CHECK(sharedBatches > 0);  // the test exercised sharing at all
}

}  // namespace

TEST_CASE("map sharing, the paper's order: no map rebuilt while held, every ray counted once", "[parallel][tsan]") {
    stressMapSharing(1);
}

TEST_CASE("map sharing, overlapped: no map rebuilt while held, every ray counted once", "[parallel][tsan]") {
    stressMapSharing(2);
}

TEST_CASE("the three methods converge to the path tracer's image on the Cornell box, and to each other",
          "[parallel][agreement]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    RenderSettings pt = RenderSettings::ofScene(*scene);
    pt.integrator = IntegratorType::PathTracer;
    const test::BlockEstimates reference = test::renderBlocks(*scene, pt, 400, 16);
    struct Arrangement {
        const char* name;
        ParallelMethod method;
        MapSharingOrder sharing;
    };
    const Arrangement arrangements[] = {{"sync", ParallelMethod::Sync, MapSharingOrder::Paper},
                                        {"async", ParallelMethod::Async, MapSharingOrder::Paper},
                                        {"semisync", ParallelMethod::SemiSync, MapSharingOrder::Overlapped},
                                        {"semisync (paper)", ParallelMethod::SemiSync, MapSharingOrder::Paper}};
    std::vector<test::BlockEstimates> renders;
    uint64_t seed = 11;
    for (const Arrangement& a : arrangements) {
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.spbpm.method = a.method;
        s.spbpm.mapSharing = a.sharing;
        s.threads = 4;
        s.spbpm.groups = 2;
        s.seed = seed++;  // independent of each other and of the path tracer
        s.spbpm.initialRadiusPixels *= 64.0 / 256.0;  // the world radius of the full-size render
        renders.push_back(test::renderBlocks(*scene, s, 200, 16));
        test::checkEstimatesAgree(reference, renders.back(), "pt", a.name);
    }
    for (size_t i = 0; i < renders.size(); ++i)
        for (size_t j = i + 1; j < renders.size(); ++j)
            test::checkEstimatesAgree(renders[i], renders[j], arrangements[i].name, arrangements[j].name);
}

TEST_CASE("a semisync render of one-thread groups", "[parallel]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 32);
    RenderSettings s = RenderSettings::ofScene(*scene);
    s.spbpm.method = ParallelMethod::SemiSync;
    s.threads = 4;
    s.iterations = 6;
    FilmAccumulator film = makeFilm(*scene, s);
    RenderStats stats = renderProgressively(*scene, s, film);
    CHECK(stats.iterations == 6);
    CHECK(stats.layout.groups == 4);
    CHECK(stats.counts.rejectedSamples == 0);
    CHECK(stats.counts.backwardPaths == 6 * 32 * 32);
    CHECK(meanLuminance(film.image()) > 0);
}
