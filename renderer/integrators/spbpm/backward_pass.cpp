#include "integrators/spbpm/backward_pass.h"
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include "integrators/common/direct_light.h"
#include "integrators/integrator.h"
#include "integrators/spbpm/kernel_area.h"

namespace spbpm {

Rgb BackwardPass::tracePath(uint32_t pixel, Rng& rng, float radius2Factor, BackwardPhoton& photon, bool& found,
                            RayCounts& counts) const {
    const int width = scene_.film.width;
    Ray ray = scene_.camera.generateRay(float(pixel % width) + rng.uniform(), float(pixel / width) + rng.uniform());
    Rgb L, beta(1);
    double pathLength = 0;  // for the pixel footprint at the backward photon
    found = false;
    for (int segments = 1; segments <= settings_.maxDepth; ++segments) {
        auto hit = scene_.geometry->intersectSurface(ray, counts.backwardRays);
        // Everything before the first non-specular vertex is a specular chain from
        // the camera: emission seen on it takes full weight.
        L += beta * emissionSeen(scene_, ray.o, ray.d, hit, 0, true);
        if (!hit) break;
        pathLength += double(hit->t);
        const Material& material = *hit->shape->material;
        Vec3 wo = -ray.d;
        if (segments == settings_.maxDepth) break;
        if (!material.isSpecular()) {
            // Ld: light sampling, then one BSDF-sampled ray for the other MIS half.
            Rgb direct = sampleDirectLight(scene_, *hit, wo, rng, counts.backwardRays);
            if (auto s = material.sample(*hit, wo, rng.uniform(), {rng.uniform(), rng.uniform()}, Transport::Radiance)) {
                Ray bsdfRay{offsetOrigin(*hit, s->wi), s->wi};
                auto next = scene_.geometry->intersectSurface(bsdfRay, counts.backwardRays);
                direct += s->weight * emissionSeen(scene_, hit->p, s->wi, next, s->pdf, false);
            }
            L += beta * direct;
            float footprint = float(pathLength) * scene_.camera.pixelAngle() * float(settings_.initialRadiusPixels);
            photon.p = hit->p;
            photon.ng = faceForward(hit->ng, wo);
            photon.ns = faceForward(hit->ns, wo);
            photon.beta = beta;
            photon.f = material.eval(*hit, wo, wo);  // Kind::Diffuse is Lambertian: any wi of the hemisphere
            photon.radius2 = footprint * footprint * radius2Factor;
            photon.segments = uint16_t(segments);  // max_depth is at most 65535
            photon.kernelArea = kernelArea(*scene_.geometry, photon, settings_.edgeProbes, rng, counts.backwardRays);
            found = photon.radius2 > 0;
            break;
        }
        auto s = material.sample(*hit, wo, rng.uniform(), {rng.uniform(), rng.uniform()}, Transport::Radiance);
        if (!s) break;
        beta *= s->weight;
        ray = Ray{offsetOrigin(*hit, s->wi), s->wi};
    }
    return L;
}

BackwardPass::Result BackwardPass::trace(const std::vector<uint32_t>& pixels, int64_t index, double radius2Factor,
                                         RayCounts& counts) const {
    Result result;
    const size_t n = pixels.size();
    result.direct.resize(n);
    std::vector<BackwardPhoton> slots(n);
    std::vector<uint8_t> found(n, 0);
    tbb::combinable<RayCounts> local;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
        RayCounts& c = local.local();
        for (size_t i = r.begin(); i != r.end(); ++i) {
            Rng rng = rngFor(settings_.seed, index, pixels[i]);
            bool f = false;
            Rgb L = tracePath(pixels[i], rng, float(radius2Factor), slots[i], f, c);
            if (!L.isFinite()) {
                ++c.rejectedSamples;
                L = Rgb(0);
            }
            if (f && !slots[i].beta.isFinite()) {
                ++c.rejectedSamples;
                f = false;
            }
            slots[i].slot = uint32_t(i);
            result.direct[i] = L;
            found[i] = f;
            ++c.backwardPaths;
        }
    });
    local.combine_each([&](const RayCounts& c) { counts += c; });
    result.photons.reserve(n);
    for (size_t i = 0; i < n; ++i)
        if (found[i]) result.photons.push_back(slots[i]);
    return result;
}

}  // namespace spbpm
