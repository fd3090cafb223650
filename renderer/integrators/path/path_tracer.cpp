#include "integrators/path/path_tracer.h"
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include "integrators/common/direct_light.h"
#include "integrators/common/media_tracing.h"
#include "integrators/common/timer.h"

namespace spbpm {

Rgb PathTracer::radiance(Ray ray, Rng& rng, RayCounts& counts) const {
    Rgb L, beta(1);
    bool specular = true;  // the camera counts as specular: emission seen directly takes full weight
    float bsdfPdf = 0;
    Vec3 from = ray.o;
    const Medium* medium = scene_.cameraMedium;
    // max_depth counts path segments, as Mitsuba's does: 1 shows only emitters.
    for (int segments = 1; segments <= settings_.maxDepth; ++segments) {
        // Delta tracking: reaching a surface (or escaping) through a medium happens
        // with the probability of the transmittance, so no T factor appears here.
        Scattering event = nextScattering(scene_, ray, medium, rng, beta, counts.backwardRays);
        ScatteringVertex vertex;
        if (event.kind == Scattering::Kind::Medium) {
            vertex = ScatteringVertex::inMedium(event.p, medium);
        } else {
            const SurfaceHit* hit = event.surface();
            L += beta * emissionSeen(scene_, from, ray.d, hit, bsdfPdf, specular);
            if (!hit) break;
            vertex = ScatteringVertex::onSurface(*hit, medium);
        }
        if (segments == settings_.maxDepth || beta.isBlack()) break;
        Vec3 wo = -ray.d;
        bool diffuse = !vertex.hit || !vertex.hit->shape->material->isSpecular();
        if (diffuse) L += beta * sampleDirectLight(scene_, vertex, wo, rng, counts.backwardRays);
        auto s = vertex.sample(wo, rng, Transport::Radiance);
        if (!s) break;
        beta *= s->weight;
        specular = s->specular;
        bsdfPdf = s->pdf;
        from = vertex.position();
        medium = vertex.mediumToward(scene_, s->wi);
        ray = Ray{vertex.origin(s->wi), s->wi};
        if (segments >= 4) {  // Russian roulette on the throughput
            float survive = std::min(1.0f, beta.maxValue());
            if (rng.uniform() >= survive) break;
            beta *= 1 / survive;
        }
    }
    return L;
}

void PathTracer::render(int64_t first, int64_t count, FilmAccumulator& film, RayCounts& counts, TimeSplit& time) {
    Timer timer;
    for (int64_t i = first; i < first + count; ++i) iterate(i, film, counts);
    film.completeIterations(count);
    time.backward += timer.seconds();
}

void PathTracer::iterate(int64_t index, FilmAccumulator& film, RayCounts& counts) const {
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
    local.combine_each([&](const RayCounts& c) { counts += c; });
}

}  // namespace spbpm
