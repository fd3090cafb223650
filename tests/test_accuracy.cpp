// The render's own error estimate against the true error, measured against the
// exact images of the closed emitting sphere and the exact rooms, and against
// the Mitsuba references of the Cornell box, the fog box and the smoke
// (box-filtered down to the test film, which also divides their own noise by
// the pixels each test pixel averages): it must stay within [0.7, 1.4] of the
// truth over the whole run, for SPBPM (whose photon estimate is biased while
// the radii are large) and for the path tracer; and a render told to stop at
// an accuracy target must have reached it.
#include <catch2/catch.hpp>
#include <tbb/global_control.h>
#include <cmath>
#include <fstream>
#include <random>
#include <nlohmann/json.hpp>
#include "integrators/render_loop.h"
#include "integrators/spbpm/radius_schedule.h"
#include "film/accuracy.h"
#include "output/exr.h"
#include "render_check.h"
#include "film/error_estimate.h"

using namespace spbpm;

namespace {

/// The reference image averaged over factor x factor blocks.
FloatImage downsampled(const FloatImage& image, int factor) {
    FloatImage out(image.width / factor, image.height / factor);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            RgbSum sum;
            for (int dy = 0; dy < factor; ++dy)
                for (int dx = 0; dx < factor; ++dx) sum.add(image.at(x * factor + dx, y * factor + dy));
            out.pixels[size_t(y) * out.width + x] = sum.scaled(1.0 / (factor * factor));
        }
    return out;
}

/// A size x size image of luminance `value` everywhere.
FloatImage uniformImage(int size, float value) {
    FloatImage image(size, size);
    std::fill(image.pixels.begin(), image.pixels.end(), Rgb(value));
    return image;
}

/// An image to measure the true error against, with its own error (relative
/// RMS, as the metric), which the measured error holds in quadrature.
struct Reference {
    FloatImage image;
    double noise = 0;
};

/// A Mitsuba reference box-filtered to size x size: averaging f x f pixels
/// divides its own per-pixel noise (its JSON's estimated_error) by f.
Reference reference(const std::string& name, int size) {
    const std::string base = std::string(SPBPM_SOURCE_DIR) + "/tests/references/" + name;
    FloatImage full = readExr(base + ".exr");
    std::ifstream json(base + ".json");
    const double ownError = nlohmann::json::parse(json).at("estimated_error").get<double>();
    const int factor = full.width / size;
    return {downsampled(full, factor), ownError / factor};
}

Reference exact(int size, float value) { return {uniformImage(size, value), 0}; }

/// Adds synthetic iteration i to every pixel of the film, each a grey value()
/// of direct light, and completes it.
void addIteration(FilmAccumulator& film, int i, const std::function<double()>& value) {
    for (size_t p = 0; p < size_t(film.sums().width) * film.sums().height; ++p) {
        ComponentRgb v;
        v[LightComponent::Direct] = Rgb(float(value()));
        film.add(p, i, v);
    }
    film.completeIterations(1);
}

/// Renders `iterations` iterations in phases of `phase` and checks, at the end
/// of every phase after the first tenth of the run (and once the estimate
/// exists), that the estimated error is within [0.7, 1.4] of the true error
/// against the reference (its own noise taken out in quadrature).
void checkEstimateTracksTruth(const Scene& scene, const RenderSettings& settings, const Reference& ref,
                              int iterations, int phase) {
    const int threads = settings.resolvedThreads();
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
    auto integrator = makeIntegrator(scene, settings, threads);
    FilmAccumulator film = makeFilm(scene, settings);
    RayCounts counts;
    TimeSplit time;
    while (film.iterations() < iterations) {
        integrator->render(film.iterations(), phase, film, counts, time);
        const double measured = relativeRmsError(film.image(), ref.image);
        const double estimated = estimatedError(film), truth = std::sqrt(std::max(0.0, measured * measured - ref.noise * ref.noise));
        INFO(kIntegratorNames.name(settings.integrator) << " after " << film.iterations() << " iterations: estimated " << estimated
                                 << ", true " << truth);
        if (film.iterations() >= iterations / 10 && std::isfinite(estimated)) {
            CHECK(estimated >= 0.7 * truth);
            CHECK(estimated <= 1.4 * truth);
        }
    }
}

}  // namespace

TEST_CASE("accuracy: a film of synthetic unbiased iterations estimates their noise, and no bias", "[accuracy]") {
    // Every pixel of every iteration is 1 + sigma N(0, 1), independent of the
    // others, on a film with SPBPM's bias weight: the error of the mean is
    // sigma / sqrt(n), and the estimate must find no bias. Its variance term
    // averages 4096 pixels' estimates of 7 degrees of freedom each, so it is
    // known to about 1 %: 10 % is many of its standard errors.
    const int size = 64, iterations = 400;
    const double sigma = 0.5;
    FilmAccumulator film(size, size, radiusBiasWeight(2.0 / 3.0));
    const FloatImage one = uniformImage(size, 1.0f);
    std::mt19937_64 random(7);
    std::normal_distribution<double> noise(0.0, sigma);
    for (int i = 0; i < iterations; ++i) {
        addIteration(film, i, [&] { return 1 + noise(random); });
        if (film.iterations() % 100 != 0) continue;
        const double n = double(film.iterations()), truth = relativeRmsError(film.image(), one);
        INFO("after " << n << " iterations: estimated " << estimatedError(film) << ", true " << truth);
        CHECK(truth == Approx(sigma / std::sqrt(n)).epsilon(0.03));  // the film is as built
        CHECK(estimatedError(film) == Approx(sigma / std::sqrt(n)).epsilon(0.1));
    }
}

TEST_CASE("accuracy: a film with an injected bias that shrinks as the radius estimates it", "[accuracy]") {
    // Iteration i of every pixel is 1 + b w_i + sigma N(0, 1), w_i = r_i / r_1,
    // the bias model of SPBPM's film: the true error of the mean is
    // sqrt(sigma^2 / n + (b mean(w))^2), and after 400 iterations the bias is
    // 9 times the noise. The estimate must stay within [0.7, 1.4] of the truth
    // as the bias comes to dominate (it reads about 0.8 of it then: the fitted
    // bias counts only beyond its own standard error), far above the noise
    // alone.
    const int size = 64, iterations = 400;
    const double sigma = 0.5, b = 0.5;
    const auto weight = radiusBiasWeight(2.0 / 3.0);
    FilmAccumulator film(size, size, weight);
    const FloatImage one = uniformImage(size, 1.0f);
    std::mt19937_64 random(8);
    std::normal_distribution<double> noise(0.0, sigma);
    for (int i = 0; i < iterations; ++i) {
        addIteration(film, i, [&] { return 1 + b * weight(i) + noise(random); });
        if (film.iterations() % 100 != 0) continue;
        const double n = double(film.iterations()), truth = relativeRmsError(film.image(), one);
        const double estimated = estimatedError(film), noiseAlone = sigma / std::sqrt(n);
        INFO("after " << n << " iterations: estimated " << estimated << ", true " << truth << ", noise alone " << noiseAlone);
        CHECK(estimated >= 0.7 * truth);
        CHECK(estimated <= 1.4 * truth);
        CHECK(truth > 4 * noiseAlone);
    }
}

TEST_CASE("accuracy: the estimate follows the true error in the closed emitting sphere", "[accuracy]") {
    // L = Le / (1 - rho) = 2 in every pixel, and SPBPM's estimate has no bias
    // at all there (the part of a sphere within distance r of one of its points
    // has area pi r^2 exactly): the noise of the bias term must not be taken for
    // bias. At the 256 x 256 of the project's scenes; the synchronous method,
    // for a run that repeats.
    const int size = 256;
    auto scene = Scene::fromText(R"(
camera: {fov: 60, look_at: {origin: [0, 0, 0], target: [0, 0, -1], up: [0, 1, 0]}}
film: {width: 256, height: 256}
materials: {wall: {type: diffuse, reflectance: 0.5}}
shapes:
  - {type: sphere, center: [0, 0, 0], radius: 1, material: wall, emission: 1, two_sided: true}
render: {max_depth: 1000, method: sync}
)",
                                 "/tmp/spbpm-tests/closed-sphere.yaml");
    checkEstimateTracksTruth(*scene, RenderSettings::ofScene(*scene), exact(size, 2.0f), 192, 16);
}

TEST_CASE("accuracy: the estimate follows the true error on the Cornell box, for SPBPM, spbpm-mis and the path tracer",
          "[accuracy]") {
    // 128 x 128 for SPBPM: a smaller film has too few pixels for a steady
    // estimate of its bias.
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 128);
    const Reference ref = reference("cornell-box", 128);
    RenderSettings s = RenderSettings::ofScene(*scene);
    checkEstimateTracksTruth(*scene, s, ref, 320, 16);
    s.integrator = IntegratorType::SpbpmMis;  // with its budget
    checkEstimateTracksTruth(*scene, s, ref, 320, 16);

    auto small = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    RenderSettings pt = RenderSettings::ofScene(*small);
    pt.integrator = IntegratorType::PathTracer;
    checkEstimateTracksTruth(*small, pt, reference("cornell-box", 64), 320, 16);
}

TEST_CASE("accuracy: the estimate follows the true error in the fog box and the smoke", "[accuracy][media]") {
    const int size = 64;
    for (const char* name : {"fog-box", "smoke"}) {
        INFO(name);
        auto scene = test::loadProjectScene(std::string("scenes/") + name + "/scene.yaml", size);
        for (IntegratorType integrator : {IntegratorType::Spbpm, IntegratorType::SpbpmMis}) {
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = integrator;
            checkEstimateTracksTruth(*scene, s, reference(name, size), 160, 16);
        }
    }
}

TEST_CASE("accuracy: a render stops once the estimate meets the target, and has met it", "[accuracy]") {
    const int size = 128;
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", size);
    const FloatImage ref = reference("cornell-box", size).image;
    for (double target : {0.08, 0.04}) {
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.accuracy = target;
        s.timeLimit = 120;
        FilmAccumulator film = makeFilm(*scene, s);
        RenderStats stats = renderProgressively(*scene, s, film);
        const double truth = relativeRmsError(film.image(), ref);
        INFO("target " << target << ": stopped after " << stats.iterations << " iterations, estimated "
                       << stats.estimatedError << ", true " << truth);
        CHECK(stats.stopReason == "accuracy");
        CHECK(stats.estimatedError <= target);
        CHECK(truth <= 1.2 * target);
    }
}

TEST_CASE("accuracy: the estimate follows the true error in exact rooms, for SPBPM, spbpm-mis and the path tracer",
          "[accuracy][exact]") {
    // Every pixel is 2 (tests/test_exact_rooms.cpp), at 128 x 128 for SPBPM (a
    // steady bias fit needs the pixels): the cube, the thin partition, and the
    // cube filled with albedo-1 fog.
    for (const char* room : {"box", "partition", "fog-filled"}) {
        INFO(room);
        for (auto [integrator, size] : {std::pair{IntegratorType::Spbpm, 128}, std::pair{IntegratorType::SpbpmMis, 128},
                                        std::pair{IntegratorType::PathTracer, 64}}) {
            auto scene = test::loadProjectScene(std::string("tests/scenes/rooms/") + room + ".yaml", size,
                                                {{"width: 32", "width: " + std::to_string(size)},
                                                 {"height: 32", "height: " + std::to_string(size)}});
            RenderSettings s = RenderSettings::ofScene(*scene);
            s.integrator = integrator;
            s.spbpm.method = ParallelMethod::Sync;
            checkEstimateTracksTruth(*scene, s, exact(size, 2.0f), 192, 16);
        }
    }
}

TEST_CASE("accuracy: each pixel's error (the EXR's error.Y) is the spread of that pixel's true error", "[accuracy]") {
    // z_p = (Y_p - Yref_p) / e_p over the Cornell box's 4096 pixels, against
    // the Mitsuba reference (whose per-pixel noise, a quarter of its 0.7 %
    // after the box filter, is far below the render's): for a calibrated e its
    // robust spread (median |z| / 0.6745) is 1, known here to a few percent.
    // Each pixel's bias term taken whole (noise that may be negative) gave
    // spreads of 0.3 to 0.6 and an error of 0 on most pixels.
    auto scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 64);
    const Reference ref = reference("cornell-box", 64);
    RenderSettings s = RenderSettings::ofScene(*scene);
    s.iterations = 320;
    FilmAccumulator film = makeFilm(*scene, s);
    renderProgressively(*scene, s, film);
    const std::vector<float> error = errorImage(film);
    const FloatImage image = film.image();
    // An error of 0 is right only where the pixel is exact (black: outside the box).
    const double tiny = 1e-3 * meanLuminance(ref.image);
    std::vector<double> z;
    size_t zeros = 0;
    for (size_t p = 0; p < error.size(); ++p) {
        const double d = std::abs(luminance(image.pixels[p]) - luminance(ref.image.pixels[p]));
        zeros += error[p] == 0 && d > tiny;
        if (error[p] > 0) z.push_back(d / error[p]);
    }
    std::nth_element(z.begin(), z.begin() + std::ptrdiff_t(z.size() / 2), z.end());
    const double spread = z[z.size() / 2] / 0.6745;
    const double beyond4 = double(std::count_if(z.begin(), z.end(), [](double v) { return v > 4; })) / double(z.size());
    INFO("robust spread " << spread << ", share beyond 4: " << beyond4 << ", inexact pixels without an error: " << zeros);
    CHECK(zeros <= error.size() / 100);
    CHECK(spread >= 0.8);
    CHECK(spread <= 1.25);
    CHECK(beyond4 <= 0.02);  // a Student t of 7 degrees of freedom (the buckets'): 0.5 %
}
