// ForwardPass::trace, inline so that the deposit call compiles into the loop.
#pragma once
#include "integrators/integrator.h"

namespace spbpm {

/// Forward-ray random streams sit above every pixel stream of the same iteration.
inline constexpr uint64_t kForwardStreamBase = uint64_t(1) << 40;

template <typename Deposit>
void ForwardPass::trace(int64_t index, uint64_t rayIndex, RayCounts& counts, Deposit&& deposit) const {
    ++counts.forwardRays;
    if (scene_.lightSampler.empty()) return;
    Rng rng = rngFor(settings_.seed, index, kForwardStreamBase + rayIndex);
    float uLight = rng.uniform();
    auto [light, pick] = scene_.lightSampler.sample(uLight);
    auto e = light->sampleEmission({rng.uniform(), rng.uniform()}, {rng.uniform(), rng.uniform()}, uLight);
    if (!e) return;
    Rgb flux = e->flux / pick;  // Phi_0 = Le |cos| / (P(light) p(y_0) p(w_0))
    Ray ray{e->o, e->d};
    int scatterings = 0;
    for (int segments = 1; segments < settings_.maxDepth; ++segments) {
        auto hit = scene_.geometry->intersectSurface(ray, counts.forwardSegments);
        if (!hit) return;
        const Material& material = *hit->shape->material;
        Vec3 wi = -ray.d;
        if (!material.isSpecular() && scatterings > 0)
            deposit(ForwardHit{hit->p, faceForward(hit->ng, wi), wi, flux, segments});
        auto s = material.sample(*hit, wi, rng.uniform(), {rng.uniform(), rng.uniform()}, Transport::Importance);
        if (!s) return;
        // Flux transport with shading normals needs the adjoint correction
        // |wi . ns| |wo . ng| / (|wi . ng| |wo . ns|) (Veach 1997, 5.3).
        float correction = std::abs(dot(wi, hit->ns) * dot(s->wi, hit->ng)) /
                           std::abs(dot(wi, hit->ng) * dot(s->wi, hit->ns));
        Rgb next = flux * s->weight * (std::isfinite(correction) ? correction : 0.0f);
        // Russian roulette that keeps the flux of surviving rays about constant.
        float survive = std::min(1.0f, luminance(next) / std::max(luminance(flux), 1e-30f));
        if (!(survive > 0) || rng.uniform() >= survive) return;
        flux = next / survive;
        ray = Ray{offsetOrigin(*hit, s->wi), s->wi};
        ++scatterings;
    }
}

}  // namespace spbpm
