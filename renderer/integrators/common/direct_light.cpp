#include "integrators/common/direct_light.h"
#include "core/warp.h"

namespace spbpm {

Rgb sampleDirectLight(const Scene& scene, const SurfaceHit& hit, Vec3 wo, Rng& rng, uint64_t& shadowRays) {
    if (scene.lightSampler.empty()) return Rgb(0);
    float uLight = rng.uniform();
    auto [light, pick] = scene.lightSampler.sample(uLight);
    auto ls = light->sampleLi(hit.p, {rng.uniform(), rng.uniform()}, uLight);
    if (!ls || ls->pdf <= 0) return Rgb(0);
    const Material& material = *hit.shape->material;
    Rgb f = material.eval(hit, wo, ls->wi);
    if (f.isBlack()) return Rgb(0);
    Vec3 origin = offsetOrigin(hit, ls->wi);
    ++shadowRays;
    bool blocked = ls->infinite ? scene.geometry->occluded(Ray{origin, ls->wi, INFINITY})
                                : scene.geometry->occluded(origin, ls->target);
    if (blocked) return Rgb(0);
    float pdfLight = pick * ls->pdf;
    float weight = ls->delta ? 1.0f : powerHeuristic(pdfLight, material.pdf(hit, wo, ls->wi));
    return f * ls->Li * (std::abs(dot(ls->wi, hit.ns)) * weight / pdfLight);
}

Rgb emissionSeen(const Scene& scene, Vec3 from, Vec3 direction, const std::optional<SurfaceHit>& hit,
                 float bsdfPdf, bool predecessorSpecular) {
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
