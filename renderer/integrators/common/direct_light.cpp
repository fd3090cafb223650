#include "integrators/common/direct_light.h"
#include "core/warp.h"
#include "integrators/common/media_tracing.h"

namespace spbpm {

Rgb sampleDirectLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays) {
    if (scene.lightSampler.empty()) return Rgb(0);
    float uLight = rng.uniform();
    auto [light, pick] = scene.lightSampler.sample(uLight);
    auto ls = light->sampleLi(v.position(), {rng.uniform(), rng.uniform()}, uLight);
    if (!ls || ls->pdf <= 0) return Rgb(0);
    Rgb f = v.f(wo, ls->wi);
    if (f.isBlack()) return Rgb(0);
    Vec3 origin = v.origin(ls->wi);
    Ray shadow = ls->infinite ? Ray{origin, ls->wi, INFINITY} : Ray{origin, ls->target - origin, 1.0f};
    Rgb T = shadowTransmittance(scene, shadow, v.mediumToward(scene, ls->wi), rng, rays);
    if (T.isBlack()) return Rgb(0);
    float pdfLight = pick * ls->pdf;
    float weight = ls->delta ? 1.0f : powerHeuristic(pdfLight, v.pdf(wo, ls->wi));
    return f * T * ls->Li * (weight / pdfLight);
}

Rgb directLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays) {
    Rgb L = sampleDirectLight(scene, v, wo, rng, rays);
    if (auto s = v.sample(wo, rng, Transport::Radiance)) {
        Rgb T(1);
        auto next = traceTransmittance(scene, Ray{v.origin(s->wi), s->wi}, v.mediumToward(scene, s->wi), rng, T, rays);
        if (!T.isBlack()) L += s->weight * T * emissionSeen(scene, v.position(), s->wi, next ? &*next : nullptr, s->pdf, s->specular);
    }
    return L;
}

Rgb emissionSeen(const Scene& scene, Vec3 from, Vec3 direction, const SurfaceHit* hit, float bsdfPdf,
                 bool predecessorSpecular) {
    if (!hit) {
        Rgb L;
        for (const ConstantEnvironment* env : scene.environments) {
            float w = predecessorSpecular
                          ? 1.0f
                          : powerHeuristic(bsdfPdf, scene.lightSampler.probability(env) * ConstantEnvironment::pdfLi());
            L += env->Le() * w;
        }
        return L;
    }
    const AreaLight* light = hit->shape->light;
    if (!light) return Rgb(0);
    Rgb Le = light->Le(*hit, -direction);
    if (Le.isBlack() || predecessorSpecular) return Le;
    float pdfLight = scene.lightSampler.probability(light) * light->pdfLi(from, *hit);
    return Le * powerHeuristic(bsdfPdf, pdfLight);
}

}  // namespace spbpm
