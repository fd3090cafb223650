// Independent estimates of an integrator's mean, per block of pixels: what a
// check of its image against an exact value or another integrator needs (the
// tests' render_check.h, bench/emitting_media.cpp). Iterations are independent
// estimates, so the spread of their per-iteration means gives each block mean
// its standard error.
#pragma once
#include <tbb/global_control.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>
#include "film/film_accumulator.h"
#include "integrators/registry.h"
#include "scene/scene.h"

namespace spbpm {

struct Estimate {
    double mean = 0, standardError = 0;
};

/// Pixel blocks of blockSize^2 over the film, in row-major order of blocks.
struct BlockEstimates {
    int blocksX = 0, blocksY = 0;
    std::vector<Estimate> blocks;
    Estimate whole;
};

/// Renders `iterations` iterations of the scene's integrator and returns the
/// luminance mean of every block (and of the image), each with its standard error:
/// of the whole image, or of one light component's layer. A pixel is used only
/// if keep(x, y) (all when keep is empty). Each estimate is one phase of
/// perEstimate iterations rendered into a film of its own (several, to test how
/// the methods interleave and merge them); the standard errors come from the
/// spread of the iterations / perEstimate estimates.
inline BlockEstimates renderBlocks(const Scene& scene, const RenderSettings& settings, int iterations, int blockSize,
                                   const std::function<bool(int, int)>& keep = {},
                                   std::optional<LightComponent> component = std::nullopt, int perEstimate = 1) {
    const int w = scene.film.width, h = scene.film.height;
    BlockEstimates out;
    out.blocksX = (w + blockSize - 1) / blockSize;
    out.blocksY = (h + blockSize - 1) / blockSize;
    const size_t nb = size_t(out.blocksX) * out.blocksY;
    std::vector<double> sum(nb + 1, 0), sum2(nb + 1, 0);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(settings.resolvedThreads()));
    auto integrator = makeIntegrator(scene, settings, settings.resolvedThreads());
    RayCounts counts;
    TimeSplit time;
    const int estimates = iterations / perEstimate;
    for (int i = 0; i < estimates; ++i) {
        FilmAccumulator film(w, h);
        integrator->render(int64_t(i) * perEstimate, perEstimate, film, counts, time);
        FloatImage img = component ? film.componentImage(*component) : film.image();
        std::vector<double> bsum(nb + 1, 0), bcount(nb + 1, 0);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (keep && !keep(x, y)) continue;
                double Y = luminance(img.at(x, y));
                size_t b = size_t(y / blockSize) * out.blocksX + size_t(x / blockSize);
                bsum[b] += Y;
                bcount[b] += 1;
                bsum[nb] += Y;
                bcount[nb] += 1;
            }
        for (size_t b = 0; b <= nb; ++b) {
            double m = bcount[b] > 0 ? bsum[b] / bcount[b] : 0;
            sum[b] += m;
            sum2[b] += m * m;
        }
    }
    auto estimate = [&](size_t b) {
        double n = estimates, m = sum[b] / n;
        double var = std::max(0.0, (sum2[b] / n - m * m) * n / (n - 1));
        return Estimate{m, std::sqrt(var / n)};
    };
    for (size_t b = 0; b < nb; ++b) out.blocks.push_back(estimate(b));
    out.whole = estimate(nb);
    return out;
}

/// How many standard errors apart two independent estimates are.
inline double sigmas(const Estimate& a, const Estimate& b) {
    double se = std::sqrt(a.standardError * a.standardError + b.standardError * b.standardError);
    return std::abs(a.mean - b.mean) / std::max(se, 1e-300);
}
inline double sigmas(const Estimate& a, double exact) { return sigmas(a, Estimate{exact, 0}); }

}  // namespace spbpm
