// bench/throughput: how fast the renderer casts rays, and where its time goes.
//
//   spbpm-bench-throughput SCENE.yaml [--seconds S] [--threads N] [--effects LIST]
//
// Prints, in one run and on the same scene: the raw Embree ceiling (incoherent
// rtcIntersect1 rays between random points of the scene), then SPBPM's forward
// and backward rays per second with the time split of its steps, then the
// path tracer's rays per second. With --effects, SPBPM again with only those
// effects asked for, and the ratio of the two rays/s (what the effects left
// out by the scene analysis alone cost against leaving them out explicitly).
#include <CLI/CLI.hpp>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <cstdio>
#include "core/random.h"
#include "core/timer.h"
#include "integrators/render_loop.h"
#include "scene/scene.h"

using namespace spbpm;

namespace {

/// Incoherent rays: random origins in the scene's bounds, random directions.
double embreeCeiling(const Scene& scene, double seconds) {
    Bounds3 b = scene.geometry->bounds();
    Timer timer;
    std::atomic<uint64_t> rays{0};
    uint64_t batch = 0;
    while (timer.seconds() < seconds) {
        tbb::parallel_for(tbb::blocked_range<uint64_t>(0, 1 << 20, 4096), [&](const tbb::blocked_range<uint64_t>& r) {
            Rng rng(batch, r.begin());
            for (uint64_t i = r.begin(); i != r.end(); ++i) {
                Vec3 extent = b.diagonal();
                Vec3 o{b.lower.x + extent.x * rng.uniform(), b.lower.y + extent.y * rng.uniform(),
                       b.lower.z + extent.z * rng.uniform()};
                Vec3 d = normalize(Vec3(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f));
                scene.geometry->intersect(Ray{o, d});
            }
            rays.fetch_add(r.size(), std::memory_order_relaxed);
        });
        ++batch;
    }
    return double(rays.load()) / timer.seconds();
}

void report(const char* name, const RenderStats& s) {
    const RayCounts& c = s.counts;
    double t = s.seconds;
    std::printf("%-6s %8lld iterations in %6.2f s: %7.2f M rays/s total\n", name, (long long)s.iterations, t,
                double(c.totalRays()) / t / 1e6);
    std::printf("       backward: %7.3f M paths/s, %7.2f M rays/s\n", double(c.backwardPaths) / t / 1e6,
                double(c.backwardRays) / t / 1e6);
    if (c.forwardRays > 0) {
        std::printf("       forward:  %7.3f M rays/s (%7.2f M segments/s), %.2f deposits per forward ray\n",
                    double(c.forwardRays) / t / 1e6, double(c.forwardSegments) / t / 1e6,
                    double(c.deposits) / double(c.forwardRays));
        const TimeSplit& ts = s.time;
        double sum = ts.backward + ts.mapBuild + ts.forward + ts.deposits + ts.imageForming;
        std::printf("       time split: backward paths %4.1f%%, map build %4.1f%%, forward rays %4.1f%%, "
                    "deposits %4.1f%%, image forming %4.1f%%\n",
                    100 * ts.backward / sum, 100 * ts.mapBuild / sum, 100 * ts.forward / sum,
                    100 * ts.deposits / sum, 100 * ts.imageForming / sum);
    }
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"spbpm throughput bench"};
    std::string scenePath;
    double seconds = 10;
    int threads = 0;
    app.add_option("scene", scenePath)->required();
    app.add_option("--seconds", seconds, "Seconds per measurement");
    app.add_option("--threads", threads, "Threads (0 = every core)");
    std::string effects;
    app.add_option("--effects", effects, "Also render SPBPM with only these effects (comma-separated), and compare");
    CLI11_PARSE(app, argc, argv);
    try {
        auto scene = Scene::load(scenePath);
        int n = threads > 0 ? threads : tbb::info::default_concurrency();
        std::printf("scene %s, %dx%d, %d threads\n", scenePath.c_str(), scene->film.width, scene->film.height, n);
        {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(n));
            std::printf("embree ceiling: %7.2f M incoherent rays/s (rtcIntersect1)\n",
                        embreeCeiling(*scene, seconds / 2) / 1e6);
        }
        auto run = [&](const char* name, const char* integrator, Effects effects) {
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = *kIntegratorNames.find(integrator);
            s.effects = effects;
            s.threads = n;
            s.timeLimit = seconds;
            s.accuracy.reset();
            s.iterations.reset();
            FilmAccumulator film = makeFilm(*scene, s);
            const RenderStats stats = renderProgressively(*scene, s, film);
            report(name, stats);
            return double(stats.counts.totalRays()) / stats.seconds;
        };
        const double all = run("spbpm", "spbpm", Effects{});
        run("pt", "pt", Effects{});
        if (!effects.empty()) {
            const double only = run("spbpm*", "spbpm", Effects::parse(effects));
            std::printf("spbpm* = spbpm with effects %s only: rays/s ratio spbpm / spbpm* = %.3f\n", effects.c_str(), all / only);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm-bench-throughput: %s\n", e.what());
        return 1;
    }
    return 0;
}
