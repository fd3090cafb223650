#include "integrators/spbpm/technique_budget.h"
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include "integrators/spbpm/backward_pass.h"
#include "integrators/spbpm/pilot.h"
#include "integrators/spbpm/radius_schedule.h"

namespace spbpm {
namespace {

/// Costs in units of one backward ray, measured on the project's 2-core machine
/// (the time split of spbpm-mis on the Cornell box and the smoke): a surface
/// kernel's walls and area (surface_kernel.h), a photon's map entry, a deposit,
/// a beam query. A forward segment costs about what a backward ray does.
constexpr double kCostKernel = 2.5, kCostMapEntry = 1.0, kCostDeposit = 0.5, kCostBeamQuery = 0.35;

constexpr size_t kPilotPixels = 16384;
constexpr int kPilotIterations = 2;  // per configuration: x and x'
/// The pilot's kernels are at most this many times the first radius^2 in area.
constexpr double kMostPilotRadius2 = 16;
/// The configurations measured, and the choices of each iteration.
constexpr std::array kPilotRays = {0.25, 1.0, 4.0};
constexpr std::array kContinuations = {0.0, 0.25, 1.0};
constexpr std::array kChoiceRays = {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0};

/// One configuration's pilot iterations: each pixel's luminance per iteration, and the counts.
struct PilotRun {
    std::array<std::vector<double>, kPilotIterations> Y;
    RayCounts counts;
    uint64_t surfacePhotons = 0, volumePhotons = 0, forwardRays = 0;
};

/// The log-log line through (x0, y0) and (x1, y1) at x.
double powerLaw(double x, double x0, double y0, double x1, double y1) {
    return y0 * std::pow(y1 / y0, std::log(x / x0) / std::log(x1 / x0));
}

}  // namespace

TechniqueBudget TechniqueBudget::fixed(TechniqueMix mix) {
    TechniqueBudget budget;
    budget.fixed_ = mix;
    return budget;
}

TechniqueBudget TechniqueBudget::fromPilot(std::vector<PilotConfig> pilot, double alpha) {
    TechniqueBudget budget;
    budget.pilot_ = std::move(pilot);
    budget.alpha_ = alpha;
    return budget;
}

TechniqueBudget TechniqueBudget::ofRender(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm) {
    const TechniqueMix settings{spbpm.forwardRaysPerPixel, spbpm.pathContinuation};
    if (!spbpm.continuePaths || spbpm.techniqueBudget != TechniqueBudgetKind::Auto || !trace.effects.needsForwardRays())
        return fixed(settings);
    return fromPilot(measureTechniques(scene, trace, spbpm), spbpm.alpha);
}

/// Between the pilot's points a power law. Above them a + b / m through the
/// highest two, the form of a merge's variance (b / m, the forward rays') over
/// what no forward ray changes (a, the backward path's). Below them, as m -> 0,
/// SPBPM's estimate (q = 0) grows as the power law of the lowest two, while the
/// others tend to the path tracer's: linear in m from V_pt / q at m = 0 (the
/// paths going on with probability q, a variance at most 1 / q times).
double TechniqueBudget::variance(double m, double continuation) const {
    std::array<double, kPilotRays.size()> V{};
    size_t k = 0;
    for (const PilotConfig& c : pilot_)
        if (c.mix.forwardRaysPerPixel > 0 && c.mix.continuation == continuation) V[k++] = c.variance;
    const auto& M = kPilotRays;
    const size_t last = M.size() - 1;
    if (m > M[last]) {
        const double b = std::max(0.0, (V[last - 1] - V[last]) / (1 / M[last - 1] - 1 / M[last]));
        return std::max(V[last] - b / M[last], 0.0) + b / m;
    }
    if (m < M[0] && continuation > 0) {
        const double paths = pilot_.front().variance / continuation;
        return paths + (V[0] - paths) * m / M[0];
    }
    size_t i = 0;
    while (i + 2 < M.size() && m > M[i + 1]) ++i;
    return powerLaw(m, M[i], V[i], M[i + 1], V[i + 1]);
}

TechniqueMix TechniqueBudget::mix(int64_t index) const {
    if (pilot_.empty()) return fixed_;
    const PilotConfig& pathTracer = pilot_.front();
    const double f = radiusSquaredFactor(index + 1, alpha_);
    TechniqueMix best{0, 1};
    double least = pathTracer.variance * pathTracer.backwardCost;
    for (double q : kContinuations) {
        double backward = 0, ray = 0, deposit = 0;
        int configs = 0;
        for (const PilotConfig& c : pilot_) {
            if (c.mix.forwardRaysPerPixel == 0 || c.mix.continuation != q) continue;
            backward += c.backwardCost;
            ray += c.rayCost;
            deposit += c.depositCost;
            ++configs;
        }
        backward /= configs, ray /= configs, deposit /= configs;
        for (double n : kChoiceRays) {
            const double cost = backward + n * (ray + deposit * f);
            if (double e = variance(n * f, q) * cost; e < least) {
                least = e;
                best = {n, q};
            }
        }
    }
    return best;
}

namespace {

/// The pilot's iterations of one configuration, from iteration `index` on, over
/// `pixels` with kernels radius2 times the first radius^2 in area.
PilotRun runConfiguration(const Scene& scene, const TraceSettings& trace, const BackwardPass& backward,
                          const ForwardPass& forward, std::span<const uint32_t> pixels, TechniqueMix mix,
                          double radius2, int64_t index) {
    PilotRun run;
    run.forwardRays = uint64_t(std::ceil(mix.forwardRaysPerPixel * double(scene.film.pixelCount()) / radius2));
    for (auto& Y : run.Y) {
        BackwardPass::Result result = backward.trace(pixels, index, radius2, {}, {double(run.forwardRays), mix.continuation}, run.counts);
        run.surfacePhotons += result.photons.size();
        run.volumePhotons += result.volumePhotons.size();
        std::vector<ComponentRgb> L = std::move(result.direct);
        MapSet maps(scene);
        maps.build(result);
        traceForwardRays(forward, maps, index, run.forwardRays, trace.maxDepth, run.counts);
        maps.addMergedLight(L);
        Y.resize(pixels.size());
        for (size_t i = 0; i < pixels.size(); ++i) {
            const double y = double(luminance(L[i].total()));
            Y[i] = std::isfinite(y) ? y : 0;  // as the image forming rejects it
        }
        ++index;
    }
    return run;
}

/// What a configuration's run measured, against the pilot's image Y (eps2 the metric's eps^2).
PilotConfig configurationOf(const PilotRun& run, TechniqueMix mix, const std::vector<double>& Y, double eps2,
                            bool kernelEdges) {
    PilotConfig config{mix};
    const size_t P = Y.size();
    for (size_t i = 0; i < P; ++i) {
        const double d = run.Y[0][i] - run.Y[1][i];
        config.variance += d * d / 2 / (Y[i] * Y[i] + eps2) / double(P);
    }
    const RayCounts& n = run.counts;
    const double iterations = kPilotIterations, rays = std::max(1.0, double(run.forwardRays) * iterations);
    const double kernels = kernelEdges ? double(run.surfacePhotons) : 0;
    const double entries = double(run.surfacePhotons + run.volumePhotons);
    config.backwardCost = (double(n.backwardRays) + kCostKernel * kernels + kCostMapEntry * entries) / (double(P) * iterations);
    config.rayCost = (double(n.forwardSegments) + kCostBeamQuery * double(n.beamQueries)) / rays;
    config.depositCost = kCostDeposit * double(n.deposits + n.volumeDeposits) / rays;
    return config;
}

}  // namespace

std::vector<PilotConfig> measureTechniques(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm) {
    const BackwardPass backward(scene, trace, spbpm);
    const ForwardPass forward(scene, trace, true);
    const std::vector<uint32_t> pixels = pilotPixels(scene.film, kPilotPixels);
    const size_t P = pixels.size();
    // The pilot's film is a coarser one: its kernels grow (up to a point) to hold
    // what the render's would, with as many fewer forward rays (A N the same).
    const double radius2 = std::clamp(double(scene.film.pixelCount()) / double(P), 1.0, kMostPilotRadius2);
    std::vector<TechniqueMix> mixes{{0, 1}};  // the path tracer first
    for (double q : kContinuations)
        for (double n : kPilotRays) mixes.push_back({n, q});
    std::vector<PilotRun> runs;
    for (const TechniqueMix& mix : mixes)
        runs.push_back(runConfiguration(scene, trace, backward, forward, pixels, mix, radius2,
                                        kPilotIndex + int64_t(runs.size()) * kPilotIterations));

    // Y: the mean of the configurations that merge (the path tracer's is the noisiest).
    std::vector<double> Y(P, 0.0);
    for (size_t c = 1; c < runs.size(); ++c)
        for (const auto& y : runs[c].Y)
            for (size_t i = 0; i < P; ++i) Y[i] += y[i] / double((runs.size() - 1) * kPilotIterations);
    double mean = 0;
    for (double y : Y) mean += y / double(P);
    std::vector<PilotConfig> configs;
    for (size_t c = 0; c < runs.size(); ++c)
        configs.push_back(configurationOf(runs[c], mixes[c], Y, 1e-4 * mean * mean, spbpm.kernelEdges));
    return configs;
}

}  // namespace spbpm
