#include "integrators/spbpm/backward_pass.h"
#include <cmath>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include "integrators/common/direct_light.h"
#include "integrators/integrator.h"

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
            photon.wo = wo;
            photon.beta = beta;
            photon.f = material.eval(*hit, wo, wo);  // Kind::Diffuse is Lambertian: any wi of the hemisphere
            photon.radius2 = footprint * footprint * radius2Factor;
            photon.pixel = pixel;
            photon.segments = uint16_t(segments);  // max_depth is at most 65535
            photon.kernelArea = kernelArea(photon, rng, counts);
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

namespace {
constexpr float kCos30 = 0.8660254f;
}  // namespace

float BackwardPass::kernelArea(const BackwardPhoton& photon, Rng& rng, RayCounts& counts) const {
    const float r2 = photon.radius2, r = std::sqrt(r2);
    const int directions = settings_.edgeProbes;
    if (directions == 0 || !(r > 0)) return float(M_PI) * r2;
    // Two probes per direction, in the middle of the deposit slab: 0.05 r above the
    // surface a wall ends the disk (a concave edge); 0.05 r below it, inside a
    // solid, the solid's side ends it (a convex edge). What a probe finds counts
    // only if it is turned more than 30 degrees from the photon's surface: a
    // curved surface meeting its own tangent plane (a probe inside a sphere) does
    // not end the disk.
    Frame frame(photon.ng);
    const Vec3 lift = photon.ng * (0.05f * r);
    float phase = rng.uniform();
    double sum = 0;
    for (int k = 0; k < directions; ++k) {
        float phi = 2 * float(M_PI) * (float(k) + phase) / float(directions);
        Vec3 d = frame.toWorld({std::cos(phi), std::sin(phi), 0});
        float reach = r;
        for (Vec3 origin : {photon.p + lift, photon.p - lift})
            if (auto hit = scene_.geometry->intersectSurface(Ray{origin, d, reach}, counts.backwardRays))
                if (std::abs(dot(hit->ng, photon.ng)) < kCos30) reach = hit->t;
        sum += double(reach) * reach;
    }
    // 2 pi / directions per direction, times 1/2; never below a tenth of the disk,
    // so that a photon deep in a corner cannot divide by (almost) nothing.
    double area = M_PI * sum / directions;
    return float(std::max(area, 0.1 * M_PI * r2));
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
