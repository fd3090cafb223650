// Tests of the film's reconstruction filters (scene/pixel_filter.h): the weighted
// samples' mean is the filter's average over the film, border pixels included
// (what Mitsuba's splatting film converges to), and a render of an emitter's edge
// seen head-on gives, pixel by pixel, its exact filtered value.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "core/random.h"
#include "integrators/render_settings.h"
#include "render_check.h"
#include "scene/pixel_filter.h"
#include "scene/scene.h"

using namespace spbpm;
using Catch::Matchers::Contains;

namespace {

/// The integral of g over [a, b] by the midpoint rule on n steps, independent of
/// the filter's own closed forms (exact for the box, whose jumps fall on the ends).
double integrate(const std::function<double(double)>& g, double a, double b, int n = 40000) {
    if (b <= a) return 0;
    const double h = (b - a) / n;
    double sum = 0;
    for (int k = 0; k < n; ++k) sum += g(a + (k + 0.5) * h);
    return sum * h;
}

/// The filter about pixel k's centre, over the film's extent [0, n) cut to [a, b) of film position.
double filteredMass(const PixelFilter& f, int k, int n, double a, double b) {
    const double c = k + 0.5, lo = std::max({0.0, c - f.radius(), a}), hi = std::min({double(n), c + f.radius(), b});
    return integrate([&](double x) { return f.eval(x - c); }, lo, hi);
}

const PixelFilter kFilters[] = {PixelFilter(PixelFilter::Type::Gaussian, 2, 0.5), PixelFilter(PixelFilter::Type::Tent, 1),
                                PixelFilter(PixelFilter::Type::Box, 1.5), PixelFilter(PixelFilter::Type::Gaussian, 1.2, 0.3)};

}  // namespace

TEST_CASE("pixel filter: the weighted mean of a function is its filter average over the film", "[filter]") {
    const int width = 6, height = 4;
    // g(x, y) = gx(x) gy(y): the filter's average is a product of one-dimensional ones
    auto gx = [](double x) { return 1 + std::sin(1.3 * x); };
    auto gy = [](double y) { return 2 + y * y / 8; };
    for (PixelFilter f : kFilters) {
        f.prepare(width, height);
        for (auto [px, py] : {std::pair{2, 1}, {0, 0}, {5, 3}, {1, 3}}) {
            INFO("filter " << int(f.type()) << " radius " << f.radius() << ", pixel " << px << ", " << py);
            auto average = [&](int k, int n, const std::function<double(double)>& g) {
                const double c = k + 0.5, lo = std::max(0.0, c - f.radius()), hi = std::min(double(n), c + f.radius());
                return integrate([&](double x) { return f.eval(x - c) * g(x); }, lo, hi) / filteredMass(f, k, n, 0, n);
            };
            const double exact = average(px, width, gx) * average(py, height, gy);
            Rng rng(11, uint64_t(px * 10 + py));
            const int n = 400000;
            double sum = 0, sum2 = 0;
            for (int i = 0; i < n; ++i) {
                const float a = rng.uniform(), b = rng.uniform();
                PixelFilter::Sample s = f.sample(px, py, {a, b});
                const double v = s.weight * gx(s.x) * gy(s.y);
                sum += v;
                sum2 += v * v;
            }
            const double mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
            INFO("mean " << mean << " +- " << se << ", exact " << exact);
            CHECK(std::abs(mean - exact) < 4 * se);
            CHECK(se < 2e-3 * exact);  // the power to see a 1 % error
        }
    }
}

TEST_CASE("pixel filter: an emitter's edge seen head-on renders, pixel by pixel, its exact filtered value", "[filter][exact]") {
    // The camera looks down +z (its +x is the image's left) at an emitting wall in
    // z = 1 that covers local x > X0: the image is 1 left of film column x0 and 0 right
    // of it, and each pixel's value is the filter's mass left of x0 over its mass on the film.
    // An edge at x0 = 1.3 checks the cut at the film's border: Mitsuba 3 renders it
    // so too (0.9357 and 0.3447 in its first two columns, exact 0.9352 and 0.3437).
    const int width = 16, height = 6;
    const double tanHalf = 1;  // fov 90 along x
    for (const auto& [x0, filter] : {std::pair{8.3, "{type: gaussian}"}, {8.3, "{type: tent, radius: 1.3}"},
                                     {8.3, "{type: box, radius: 1}"}, {1.3, "{type: gaussian}"},
                                     {1.3, "{type: tent, radius: 1.3}"}, {1.3, "{type: box, radius: 1}"}}) {
        INFO(filter << ", the edge at " << x0);
        const double X0 = (1 - 2 * x0 / width) * tanHalf;
        const std::string yaml =
            "camera: {fov: 90, fov_axis: x}\n"
            "film: {width: " + std::to_string(width) + ", height: " + std::to_string(height) + ", rfilter: " + filter + "}\n"
            "shapes:\n"
            "  - {type: rectangle, emission: 1, transform: [{translate: [" + std::to_string(X0 + 5) +
            ", 0, 1]}, {rotate: {axis: [0, 1, 0], angle: 180}}, {scale: [5, 10, 1]}]}\n"
            "render: {max_depth: 1, integrator: pt, threads: 2}\n";
        auto scene = Scene::fromText(yaml, "/tmp/edge.yaml");
        const PixelFilter& f = scene->film.filter;
        RenderSettings settings = RenderSettings::ofScene(*scene);
        test::BlockEstimates pixels = test::renderBlocks(*scene, settings, 24000, 1, {}, std::nullopt, 1000);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const double exact = filteredMass(f, x, width, 0, x0) / filteredMass(f, x, width, 0, width);
                const test::Estimate& e = pixels.blocks[size_t(y * width + x)];
                INFO("pixel " << x << ", " << y << ": " << e.mean << " +- " << e.standardError << ", exact " << exact);
                CHECK(test::sigmas(e, exact) < 4.5);
                CHECK(e.standardError < 0.004);  // the power to see a 2 % error at the edge
            }
    }
}

TEST_CASE("pixel filter: the film's rfilter keys are checked", "[filter]") {
    auto errorOf = [](const std::string& filter) -> std::string {
        try {
            Scene::fromText("camera: {fov: 40}\nfilm: {rfilter: " + filter + "}\nshapes: [{type: sphere}]\n", "/tmp/f.yaml");
        } catch (const SceneError& e) {
            return e.what();
        }
        return "no error";
    };
    CHECK_THAT(errorOf("{type: gaussian, radius: 2}"), Contains("film.rfilter.radius") && Contains("4 stddev"));
    CHECK_THAT(errorOf("{type: tent, stddev: 1}"), Contains("only a gaussian"));
    CHECK_THAT(errorOf("{type: lanczos}"), Contains("film.rfilter.type") && Contains("box, tent or gaussian"));
    CHECK_THAT(errorOf("{type: box, radius: 0}"), Contains("film.rfilter.radius"));
    auto scene = Scene::fromText("camera: {fov: 40}\nfilm: {rfilter: {type: gaussian, stddev: 0.25}}\nshapes: [{type: sphere}]\n",
                                 "/tmp/f.yaml");
    CHECK(scene->film.filter.radius() == 1);
}
