#include "integrators/path/path_tracer.h"
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include "integrators/common/direct_light.h"
#include "integrators/common/timer.h"

namespace spbpm {

Rgb PathTracer::radiance(Ray ray, Rng& rng, RayCounts& counts) const {
    Rgb L, beta(1);
    bool specular = true;  // the camera counts as specular: emission seen directly takes full weight
    float bsdfPdf = 0;
    Vec3 from = ray.o;
    // max_depth counts path segments, as Mitsuba's does: 1 shows only emitters.
    for (int segments = 1; segments <= settings_.maxDepth; ++segments) {
        auto hit = scene_.geometry->intersectSurface(ray, counts.backwardRays);
        L += beta * emissionSeen(scene_, from, ray.d, hit, bsdfPdf, specular);
        if (!hit) break;
        const Material& material = *hit->shape->material;
        Vec3 wo = -ray.d;
        if (segments == settings_.maxDepth) break;
        if (!material.isSpecular()) L += beta * sampleDirectLight(scene_, *hit, wo, rng, counts.backwardRays);
        auto s = material.sample(*hit, wo, rng.uniform(), {rng.uniform(), rng.uniform()}, Transport::Radiance);
        if (!s) break;
        beta *= s->weight;
        specular = s->specular;
        bsdfPdf = s->pdf;
        from = hit->p;
        ray = Ray{offsetOrigin(*hit, s->wi), s->wi};
        if (segments >= 4) {  // Russian roulette on the throughput
            float survive = std::min(1.0f, beta.maxValue());
            if (rng.uniform() >= survive) break;
            beta *= 1 / survive;
        }
    }
    return L;
}

void PathTracer::iterate(int64_t index, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) {
    Timer timer;
    const int width = scene_.film.width;
    tbb::combinable<RayCounts> local;
    tbb::parallel_for(tbb::blocked_range<int>(0, scene_.film.pixelCount(), 256), [&](const tbb::blocked_range<int>& r) {
        RayCounts& c = local.local();
        for (int p = r.begin(); p != r.end(); ++p) {
            Rng rng = rngFor(settings_.seed, index, uint64_t(p));
            float x = float(p % width) + rng.uniform(), y = float(p / width) + rng.uniform();
            Rgb L = radiance(scene_.camera.generateRay(x, y), rng, c);
            ++c.backwardPaths;
            if (!L.isFinite()) {
                ++c.rejectedSamples;
                L = Rgb(0);
            }
            film.add(size_t(p), index, L);
        }
    });
    film.endIteration();
    local.combine_each([&](const RayCounts& c) { counts += c; });
    time.backward += timer.seconds();
}

}  // namespace spbpm
