#include "integrators/spbpm/phase_mix.h"
#include <algorithm>
#include <array>
#include <cmath>
#include "core/warp.h"
#include "integrators/spbpm/backward_pass.h"
#include "integrators/spbpm/forward_pass.h"
#include "integrators/spbpm/map_set.h"
#include "integrators/spbpm/pilot.h"
#include "integrators/spbpm/radius_schedule.h"

namespace spbpm {
namespace {

constexpr int kPilotIterations = 4;
constexpr size_t kPilotPixels = 16384;

}  // namespace

PhaseMix PhaseMix::fixed(MergeShares shares) {
    PhaseMix mix;
    mix.fixed_ = shares;
    return mix;
}

PhaseMix PhaseMix::fromMoments(const PhaseMixMoments& moments, double alpha) {
    PhaseMix mix;
    mix.moments_ = moments;
    mix.alpha_ = alpha;
    return mix;
}

PhaseMix PhaseMix::ofRender(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm) {
    if (spbpm.continuePaths) return fixed({});  // spbpm-mis: its weights share p, not the clip
    if (spbpm.phaseClipMerge) return fixed({1, float(*spbpm.phaseClipMerge)});
    const float q = spbpm.phaseMax();
    const bool clipped = std::any_of(scene.media.begin(), scene.media.end(),
                                     [&](const std::unique_ptr<Medium>& m) { return m->phase().maxValue() > q; });
    // Below the clip all is merged: without a medium above it there is nothing to choose.
    if (!clipped || !trace.effects.has(LightComponent::Volume)) return fixed({});
    return fromMoments(measurePhaseMix(scene, trace, spbpm), spbpm.alpha);
}

MergeShares PhaseMix::shares(int64_t index) const {
    if (!moments_) return fixed_;
    const PhaseMixMoments& m = *moments_;
    if (m.photons == 0) return {};
    // E[E^2] on a grid of shares, the merges' covariances at this iteration's
    // radius; ties go to merging, which costs no rays. The part below the clip
    // stays merged (lambda_b = 1): traced, it gave a point light in chromatic fog
    // rare samples a thousand times the pixel (tests/test_media.cpp, the camera
    // and a light inside chromatic fog) that the path tracer alone did not.
    const double grow = 1 / radiusSquaredFactor(index + 1, alpha_);
    auto secondMoment = [&](const double (&lambda)[2]) {
        double e2 = 0;
        for (int x = 0; x < 2; ++x) {
            e2 += (1 - lambda[x]) * m.tracedSquare[x];
            for (int y = 0; y < 2; ++y) {
                const double both = 0.5 * (m.product[x][y] + m.product[y][x]);
                e2 += lambda[x] * lambda[y] * (m.mergeCovariance[x][y] * grow + both) +
                      2 * lambda[x] * (1 - lambda[y]) * m.product[x][y];
            }
        }
        return e2;
    };
    MergeShares best;
    double least = INFINITY;
    for (int a = 20; a >= 0; --a) {
        const double lambda[2] = {1, a / 20.0};
        if (double e2 = secondMoment(lambda); e2 < least) {
            least = e2;
            best.above = float(lambda[1]);
        }
    }
    return best;
}

PhaseMixMoments measurePhaseMix(const Scene& scene, const TraceSettings& trace, const SpbpmSettings& spbpm) {
    const BackwardPass backward(scene, trace, spbpm);
    const ForwardPass forward(scene, trace, false);
    const std::vector<uint32_t> pixels = pilotPixels(scene.film, kPilotPixels);
    const size_t n = pixels.size();
    const uint64_t rays = uint64_t(std::ceil(spbpm.forwardRaysPerPixel * double(n)));
    // A merge's variance goes as 1 / N: the render's N is that of the whole film.
    const double toRenderRays = double(n) / double(scene.film.pixelCount());
    PhaseMixMoments moments;
    RayCounts counts;
    for (int k = 0; k < kPilotIterations; ++k) {
        const int64_t index = kPilotIndex + k;
        BackwardPass::Result result = backward.trace(pixels, index, 1.0, {{0, 0}, true}, {}, counts);
        // Each photon twice, merging the part below the clip (slot i) and above it (slot n + i).
        std::vector<VolumePhoton> parts;
        parts.reserve(2 * result.volumePhotons.size());
        for (VolumePhoton ph : result.volumePhotons) {
            ph.merged = {ph.merged.q, 1, 0};
            parts.push_back(ph);
            ph.merged = {ph.merged.q, 0, 1};
            ph.slot += uint32_t(n);
            parts.push_back(ph);
        }
        result.volumePhotons = std::move(parts);
        const std::vector<BackwardPass::Traced> traced = std::move(result.traced);
        MapSet maps(scene);
        maps.build(result);
        traceForwardRays(forward, maps, index, rays, trace.maxDepth, counts);
        const VolumePhotonMap* volume = maps.volume();
        if (!volume || maps.forwardRays() == 0) continue;
        const double N = double(maps.forwardRays());
        std::vector<std::array<double, 2>> merged(n, {0, 0});
        std::vector<bool> has(n, false);
        for (size_t j = 0; j < volume->photons().size(); ++j) {
            const VolumePhoton& ph = volume->photons()[j];
            const size_t i = ph.slot % n;
            merged[i][ph.slot / n] = double(luminance(ph.beta * volume->flux(j))) / (N * double(kPi) * double(ph.radius2));
            has[i] = true;
        }
        for (size_t i = 0; i < n; ++i) {
            if (!has[i]) continue;
            const double P[2] = {double(luminance(traced[i].below)), double(luminance(traced[i].above))};
            const double L = P[0] + P[1];
            const auto& M = merged[i];
            if (!std::isfinite(M[0] + M[1] + L)) continue;
            for (int x = 0; x < 2; ++x) {
                moments.tracedSquare[x] += P[x] * L;
                for (int y = 0; y < 2; ++y) {
                    moments.product[x][y] += M[x] * P[y];
                    moments.mergeCovariance[x][y] += (M[x] * M[y] - 0.5 * (M[x] * P[y] + M[y] * P[x])) * toRenderRays;
                }
            }
            ++moments.photons;
        }
    }
    return moments;
}

}  // namespace spbpm
