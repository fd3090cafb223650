// A split job's tasks (IterationSlice) trace between them exactly the
// iterations of one render: the same global indices, so the same random
// numbers and radii. Combined, their films are the unsplit film up to the
// order of the sums, and so is the error estimate's bias model.
#include <catch2/catch.hpp>
#include "integrators/render_loop.h"
#include "output/checkpoint.h"
#include "render_check.h"
#include "film/error_estimate.h"

using namespace spbpm;

namespace {

/// The largest relative difference between two images' pixels.
double largestRelativeDifference(const FloatImage& a, const FloatImage& b) {
    double worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        for (double d : {a.pixels[i].r - b.pixels[i].r, a.pixels[i].g - b.pixels[i].g, a.pixels[i].b - b.pixels[i].b})
            worst = std::max(worst, std::abs(d) / (luminance(b.pixels[i]) + 1e-6));
    return worst;
}

FilmAccumulator renderSlice(const Scene& scene, RenderSettings settings, IterationSlice slice, int64_t total) {
    settings.slice = slice;
    settings.iterations = slice.share(total);
    FilmAccumulator film = makeFilm(scene, settings);
    renderProgressively(scene, settings, film);
    return film;
}

}  // namespace

TEST_CASE("The slices of a split render cover every iteration once", "[split]") {
    for (int64_t tasks : {1, 2, 3, 7})
        for (int64_t n : {0, 1, 5, 64, 1001}) {
            int64_t sum = 0;
            for (int64_t k = 0; k < tasks; ++k) {
                const IterationSlice slice{k, tasks};
                sum += slice.share(n);
                CHECK(slice.local(slice.global(5)) == 5);
                if (slice.share(n) > 0) CHECK(slice.global(slice.share(n) - 1) < n);  // its last is one of the n
            }
            CHECK(sum == n);
        }
}

TEST_CASE("A render split in tasks, combined, is the render of one machine", "[split]") {
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 24);
    // A stratified render's points are its global iterations' (stratified_sequence.h).
    for (auto [integrator, sampler] : {std::pair{"spbpm", PathSampler::Independent}, std::pair{"pt", PathSampler::Independent},
                                       std::pair{"pt", PathSampler::Stratified}}) {
        RenderSettings settings = RenderSettings::ofScene(*scene);
        settings.integrator = *kIntegratorNames.find(integrator);
        settings.sampler = sampler;
        settings.spbpm.method = ParallelMethod::Sync;  // one group: the image does not depend on how iterations fall into phases
        settings.threads = 2;
        constexpr int64_t total = 600;
        settings.iterations = total;
        FilmAccumulator whole = makeFilm(*scene, settings);
        renderProgressively(*scene, settings, whole);

        for (int64_t tasks : {2, 3}) {
            FilmAccumulator combined = makeFilm(*scene, settings);
            for (int64_t k = 0; k < tasks; ++k) combined.combine(renderSlice(*scene, settings, {k, tasks}, total));
            INFO(integrator << ", " << kPathSamplerNames.name(sampler) << ", in " << tasks << " tasks");
            CHECK(combined.iterations() == total);
            // The same iterations, summed in another order.
            CHECK(largestRelativeDifference(combined.image(), whole.image()) < 1e-5);
            // The buckets group other iterations, so the estimate is another
            // draw of the same quantity, not the same number (a noisy one at
            // a few hundred iterations: 600, so that a 35% margin holds).
            const double split = estimatedError(combined), one = estimatedError(whole);
            CHECK(std::isfinite(split));
            CHECK(split == Approx(one).epsilon(0.35));
        }
    }
}

TEST_CASE("A task's checkpoint belongs to its slice", "[split]") {
    RenderSettings a, b;
    b.slice = {1, 2};
    const std::string scene = std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-box/scene.yaml";
    CHECK(estimatorFingerprint(scene, 8, 8, a) != estimatorFingerprint(scene, 8, 8, b));
}
