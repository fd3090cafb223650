#include "integrators/spbpm/spbpm_integrator.h"
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <cmath>
#include <numeric>
#include "core/warp.h"
#include "integrators/common/timer.h"
#include "integrators/path/path_tracer.h"
#include "integrators/spbpm/radius_schedule.h"

namespace spbpm {

SpbpmIntegrator::SpbpmIntegrator(const Scene& scene, const RenderSettings& settings)
    : scene_(scene), settings_(settings), backward_(scene, settings), forward_(scene, settings),
      pixels_(size_t(scene.film.pixelCount())),
      forwardRaysPerIteration_(uint64_t(std::ceil(settings.forwardRaysPerPixel * scene.film.pixelCount()))) {
    std::iota(pixels_.begin(), pixels_.end(), 0u);
    if (scene.hasMedia()) volumeMap_ = std::make_unique<VolumePhotonMap>(scene.geometry->device());
}

void SpbpmIntegrator::iterate(int64_t index, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) {
    const double radius2Factor = radiusSquaredFactor(index + 1, settings_.alpha);
    Timer timer;

    // 1. Backward paths: direct light, and the backward photons.
    BackwardPass::Result backward = backward_.trace(pixels_, index, radius2Factor, counts);
    time.backward += timer.seconds();
    timer.reset();

    // 2. The backward photon maps and their acceleration structures.
    map_.build(std::move(backward.photons));
    if (volumeMap_) volumeMap_->build(std::move(backward.volumePhotons));
    time.mapBuild += timer.seconds();
    timer.reset();

    // 3. Forward rays from the lights, depositing into the map.
    traceForwardRays(index, counts, time);
    timer.reset();

    // 4. Image forming.
    formImage(index, backward.direct, film, counts);
    film.endIteration();
    time.imageForming += timer.seconds();
}

/// L = Le_seen + Ld + Lphot for each traced pixel, L holding Le_seen + Ld:
/// a surface photon adds beta f / (N A) * sum Phi, with A the kernel's area on the
/// surface (pi r^2 away from edges), a volume photon beta / (N pi r^2) * sum Phi f_p.
void SpbpmIntegrator::formImage(int64_t index, std::vector<Rgb>& L, FilmAccumulator& film, RayCounts& counts) const {
    const auto& photons = map_.photons();
    const double n = double(map_.forwardRays());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, photons.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t j = r.begin(); j != r.end(); ++j) {
            const BackwardPhoton& ph = photons[j];
            L[ph.slot] += ph.beta * ph.f * map_.flux(j) * float(1.0 / (n * double(ph.kernelArea)));
        }
    });
    if (volumeMap_) {
        const auto& volume = volumeMap_->photons();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, volume.size()), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t j = r.begin(); j != r.end(); ++j) {
                const VolumePhoton& ph = volume[j];
                L[ph.slot] += ph.beta * volumeMap_->flux(j) * float(1.0 / (n * double(kPi) * double(ph.radius2)));
            }
        });
    }
    std::atomic<uint64_t> rejected{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels_.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (!L[i].isFinite()) {  // no NaN or Inf reaches a pixel
                rejected.fetch_add(1, std::memory_order_relaxed);
                L[i] = Rgb(0);
            }
            film.add(pixels_[i], index, L[i]);
        }
    });
    counts.rejectedSamples += rejected.load();
}

void SpbpmIntegrator::traceForwardRays(int64_t index, RayCounts& counts, TimeSplit& time) {
    // A batch of forward rays per task: trace them all, then deposit their hits
    // (the map's prefetching pipeline wants a batch). The step's wall time is split
    // between tracing and depositing by the thread time each took.
    struct ThreadTime {
        double tracing = 0, depositing = 0, beams = 0;
    };
    Timer timer;
    tbb::combinable<RayCounts> local;
    tbb::combinable<std::vector<ForwardHit>> batches;
    tbb::combinable<std::vector<ForwardBeam>> beamBatches;
    tbb::combinable<ThreadTime> threadTime;
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, forwardRaysPerIteration_, 1024),
                      [&](const tbb::blocked_range<uint64_t>& r) {
                          RayCounts& c = local.local();
                          std::vector<ForwardHit>& hits = batches.local();
                          std::vector<ForwardBeam>& beams = beamBatches.local();
                          ThreadTime& t = threadTime.local();
                          Timer step;
                          hits.clear();
                          beams.clear();
                          for (uint64_t k = r.begin(); k != r.end(); ++k)
                              forward_.trace(
                                  index, k, c, [&](const ForwardHit& hit) { hits.push_back(hit); },
                                  [&](const ForwardBeam& beam) { beams.push_back(beam); });
                          t.tracing += step.seconds();
                          step.reset();
                          map_.deposit(hits, settings_.maxDepth, c);
                          t.depositing += step.seconds();
                          step.reset();
                          if (volumeMap_) volumeMap_->deposit(beams, settings_.maxDepth, c);
                          t.beams += step.seconds();
                      });
    local.combine_each([&](const RayCounts& c) { counts += c; });
    map_.countForwardRays(forwardRaysPerIteration_);
    ThreadTime total = threadTime.combine([](ThreadTime a, const ThreadTime& b) {
        return ThreadTime{a.tracing + b.tracing, a.depositing + b.depositing, a.beams + b.beams};
    });
    double wall = timer.seconds() / std::max(total.tracing + total.depositing + total.beams, 1e-30);
    time.forward += wall * total.tracing;
    time.deposits += wall * total.depositing;
    time.volumeDeposits += wall * total.beams;
}

std::unique_ptr<Integrator> makeIntegrator(const Scene& scene, const RenderSettings& settings) {
    if (settings.integrator == "pt") return std::make_unique<PathTracer>(scene, settings);
    return std::make_unique<SpbpmIntegrator>(scene, settings);
}

}  // namespace spbpm
