#include "integrators/spbpm/synchronous_group.h"
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include "core/warp.h"
#include "integrators/common/timer.h"
#include "integrators/spbpm/radius_schedule.h"

namespace spbpm {
namespace {

constexpr uint64_t kForwardBlock = 1024;  // forward rays per task: traced, then deposited as one batch
constexpr uint64_t kCloseBlock = 256;     // forward rays per thread between two attempts to close

}  // namespace

/// What each thread of the group keeps while it traces forward rays.
struct SynchronousGroup::ForwardWorker {
    ForwardBatch batch;
    std::vector<int> held;  // the other groups' maps this thread holds for its current block
    RayCounts counts;
    double tracing = 0;
    DepositTime deposits;
};

SynchronousGroup::SynchronousGroup(const Scene& scene, const RenderSettings& settings, int id, int threads)
    : scene_(scene), settings_(settings), id_(id), threads_(threads), arena_(threads, 1), backward_(scene, settings),
      forward_(scene, settings), maps_(scene) {}

void SynchronousGroup::share(MapSharing& sharing, std::span<PhotonMaps* const> allMaps) {
    sharing_ = &sharing;
    allMaps_ = allMaps;
}

void SynchronousGroup::assign(std::vector<uint32_t> pixels, uint64_t photonBudget) {
    pixels_ = std::move(pixels);
    chunks_ = std::max<size_t>(1, (pixels_.size() + photonBudget - 1) / std::max<uint64_t>(photonBudget, 1));
}

void SynchronousGroup::iterate(int64_t index, FilmAccumulator& film) {
    arena_.execute([&] {
        uint64_t nextForwardRay = 0;  // the rays of every chunk draw from distinct streams
        const size_t n = pixels_.size();
        for (size_t c = 0; c < chunks_; ++c) {
            size_t begin = c * n / chunks_, end = (c + 1) * n / chunks_;
            iterateChunk(index, std::span(pixels_).subspan(begin, end - begin), nextForwardRay, film);
        }
    });
}

void SynchronousGroup::iterateChunk(int64_t index, std::span<const uint32_t> pixels, uint64_t& nextForwardRay,
                                    FilmAccumulator& film) {
    Timer timer;

    // 1. Backward paths: direct light, and the backward photons.
    BackwardPass::Result backward =
        backward_.trace(pixels, index, radiusSquaredFactor(index + 1, settings_.alpha), counts_);
    time_.backward += timer.seconds();
    timer.reset();

    // 2. The backward photon maps and their acceleration structures.
    maps_.build(backward);
    time_.mapBuild += timer.seconds();

    // 3. Forward rays from the lights, depositing into the maps.
    const auto quota = uint64_t(std::ceil(settings_.forwardRaysPerPixel * double(pixels.size())));
    nextForwardRay = traceForwardRays(index, nextForwardRay, quota);
    timer.reset();

    // 4. Image forming.
    formImage(index, pixels, backward.direct, film);
    time_.imageForming += timer.seconds();
}

/// Step 3 with the paper's map sharing: open our maps; trace the quota, each
/// block of rays processed against our maps and against every other group's
/// maps open when the block starts (decided before the block is traced, so
/// which maps see a ray never depends on what the ray does); then close, and
/// while others still hold our maps, trace more rays against ours alone (and no
/// longer against theirs, so that nobody waits on anybody). Returns the index
/// after the last ray traced. Without sharing the same steps run on private maps.
uint64_t SynchronousGroup::traceForwardRays(int64_t index, uint64_t first, uint64_t quota) {
    Timer timer;
    tbb::enumerable_thread_specific<ForwardWorker> workers;
    const int maxDepth = settings_.maxDepth;
    if (sharing_) sharing_->open(id_);
    tbb::parallel_for(tbb::blocked_range<uint64_t>(first, first + quota, kForwardBlock),
                      [&](const tbb::blocked_range<uint64_t>& r) {
                          ForwardWorker& w = workers.local();
                          if (sharing_) sharing_->acquireOpen(id_, w.held);
                          traceBlock(index, r.begin(), r.end(), w);
                          maps_.process(w.batch, maxDepth, w.counts, w.deposits);
                          for (int g : w.held) allMaps_[g]->process(w.batch, maxDepth, w.counts, w.deposits);
                          w.counts.sharedProcessings += w.held.size() * w.batch.rays;
                          if (sharing_) sharing_->releaseAll(w.held);
                      });
    uint64_t next = first + quota;
    while (sharing_ && !sharing_->tryClose(id_)) {
        const uint64_t n = kCloseBlock * uint64_t(threads_);
        tbb::parallel_for(tbb::blocked_range<uint64_t>(next, next + n, kCloseBlock),
                          [&](const tbb::blocked_range<uint64_t>& r) {
                              ForwardWorker& w = workers.local();
                              traceBlock(index, r.begin(), r.end(), w);
                              maps_.process(w.batch, maxDepth, w.counts, w.deposits);
                              w.counts.closeWaitRays += w.batch.rays;
                          });
        next += n;
    }

    // The step's wall time, split between tracing and depositing by the thread
    // time each took.
    double tracing = 0, surface = 0, volume = 0;
    for (ForwardWorker& w : workers) {
        counts_ += w.counts;
        tracing += w.tracing;
        surface += w.deposits.surface;
        volume += w.deposits.volume;
    }
    double wall = timer.seconds() / std::max(tracing + surface + volume, 1e-30);
    time_.forward += wall * tracing;
    time_.deposits += wall * surface;
    time_.volumeDeposits += wall * volume;
    return next;
}

void SynchronousGroup::traceBlock(int64_t index, uint64_t begin, uint64_t end, ForwardWorker& w) const {
    Timer timer;
    w.batch.clear();
    for (uint64_t k = begin; k != end; ++k)
        forward_.trace(
            index, id_, k, w.counts, [&](const ForwardHit& hit) { w.batch.hits.push_back(hit); },
            [&](const ForwardBeam& beam) { w.batch.beams.push_back(beam); });
    w.batch.rays = end - begin;
    w.tracing += timer.seconds();
}

/// L = Le_seen + Ld + Lphot for each traced pixel, L holding Le_seen + Ld:
/// a surface photon adds beta f / (N A) * sum Phi, with A the kernel's area on the
/// surface (pi r^2 away from edges), a volume photon beta / (N pi r^2) * sum Phi f_p.
void SynchronousGroup::formImage(int64_t index, std::span<const uint32_t> pixels, std::vector<Rgb>& L,
                                 FilmAccumulator& film) {
    const BackwardPhotonMap& surface = maps_.surface();
    const auto& photons = surface.photons();
    const double n = double(maps_.forwardRays());
    tbb::parallel_for(tbb::blocked_range<size_t>(0, photons.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t j = r.begin(); j != r.end(); ++j) {
            const BackwardPhoton& ph = photons[j];
            L[ph.slot] += ph.beta * ph.f * surface.flux(j) * float(1.0 / (n * double(ph.kernelArea)));
        }
    });
    if (const VolumePhotonMap* volume = maps_.volume()) {
        const auto& photons = volume->photons();
        tbb::parallel_for(tbb::blocked_range<size_t>(0, photons.size()), [&](const tbb::blocked_range<size_t>& r) {
            for (size_t j = r.begin(); j != r.end(); ++j) {
                const VolumePhoton& ph = photons[j];
                L[ph.slot] += ph.beta * volume->flux(j) * float(1.0 / (n * double(kPi) * double(ph.radius2)));
            }
        });
    }
    tbb::enumerable_thread_specific<uint64_t> rejected(0);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, pixels.size()), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
            if (!L[i].isFinite()) {  // no NaN or Inf reaches a pixel
                ++rejected.local();
                L[i] = Rgb(0);
            }
            film.add(pixels[i], index, L[i]);
        }
    });
    for (uint64_t r : rejected) counts_.rejectedSamples += r;
}

}  // namespace spbpm
