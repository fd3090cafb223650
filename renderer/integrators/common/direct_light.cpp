#include "integrators/common/direct_light.h"
#include "core/warp.h"
#include "integrators/common/media_tracing.h"
#include "integrators/common/path_mis.h"

namespace spbpm {

Rgb sampleDirectLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays,
                      const BackwardPathMis* mis) {
    if (scene.lightSampler.empty()) return Rgb(0);
    float uLight = rng.uniform();
    auto [light, pick] = scene.lightSampler.sample(uLight);
    // (A volume's point takes a third coordinate; other lights keep their random streams.)
    const Vec2 u = rng.uniform2D();
    auto ls = light->sampleLi(v.position(), u, {uLight, light->emittingMedium() ? rng.uniform() : 0.5f});
    if (!ls || ls->pdf <= 0) return Rgb(0);
    Rgb f = v.f(wo, ls->wi);
    if (f.isBlack()) return Rgb(0);
    Vec3 origin = v.origin(ls->wi);
    Ray shadow = ls->infinite ? Ray{origin, ls->wi, INFINITY} : Ray{origin, ls->target - origin, 1.0f};
    Rgb T = shadowTransmittance(scene, shadow, v.mediumToward(scene, ls->wi), rng, rays, light->emittingMedium());
    if (T.isBlack()) return Rgb(0);
    float pdfLight = pick * ls->pdf;
    float weight;
    if (mis && mis->lightSampleMerges()) {  // balance heuristic over the three techniques (path_mis.h)
        const double bsdf = ls->delta ? 0.0 : double(v.pdf(wo, ls->wi)) / pdfLight;
        weight = balanceWeight(bsdf + mis->lightSampleRatio(*ls, v.importancePdf(ls->wi, wo), v.cosine(ls->wi)));
    } else {
        weight = ls->delta ? 1.0f : powerHeuristic(pdfLight, v.pdf(wo, ls->wi));
    }
    return f * T * ls->Li * (weight / pdfLight);
}

Rgb directLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays) {
    Rgb L = sampleDirectLight(scene, v, wo, rng, rays);
    if (auto s = v.sample(wo, rng, Transport::Radiance)) {
        Rgb T(1);
        EmissionAlongRay emitted{v.position(), s->pdf, s->specular, nullptr, {}};
        auto next = traceTransmittance(scene, Ray{v.origin(s->wi), s->wi}, v.mediumToward(scene, s->wi), rng, T, rays, &emitted);
        L += s->weight * emitted.L;
        if (!T.isBlack()) L += s->weight * T * emissionSeen(scene, v.position(), s->wi, next ? &*next : nullptr, s->pdf, s->specular);
    }
    return L;
}

namespace {

/// The weight of an emitter hit: pick its choice, pdfLight light sampling's
/// density of the direction (with pick), density the emitter's towards `from`.
float emissionWeight(float bsdfPdf, bool predecessorSpecular, float pick, float pdfLight, const EmissionDensity& density,
                     const BackwardPathMis* mis) {
    if (mis && mis->emissionMerges()) {  // balance heuristic over the three techniques (path_mis.h)
        const double nee = predecessorSpecular ? 0.0 : double(pdfLight) / bsdfPdf;
        return balanceWeight(nee + mis->emissionRatio(density, pick));
    }
    return predecessorSpecular ? 1.0f : powerHeuristic(bsdfPdf, pdfLight);
}

}  // namespace

Rgb emissionSeen(const Scene& scene, Vec3 from, Vec3 direction, const SurfaceHit* hit, float bsdfPdf,
                 bool predecessorSpecular, const BackwardPathMis* mis) {
    if (!hit) {
        Rgb L;
        for (const EnvironmentLight* env : scene.environments) {
            const Rgb Le = env->Le(direction);
            if (Le.isBlack()) continue;
            const float pick = scene.lightSampler.probability(env);
            L += Le * emissionWeight(bsdfPdf, predecessorSpecular, pick, pick * env->pdfDirection(direction),
                                     env->emissionDensity({}, -direction), mis);
        }
        return L;
    }
    const AreaLight* light = hit->shape->light;
    if (!light) return Rgb(0);
    Rgb Le = light->Le(*hit, -direction);
    if (Le.isBlack()) return Le;
    if (predecessorSpecular && !(mis && mis->emissionMerges())) return Le;
    const float pick = scene.lightSampler.probability(light);
    return Le * emissionWeight(bsdfPdf, predecessorSpecular, pick, pick * light->pdfLi(from, *hit),
                               light->emissionDensity(hit->ng, -direction), mis);
}

float mediumEmissionWeight(const Scene& scene, const Medium& medium, Vec3 x, const MediumCoefficients& c,
                           const EmissionAlongRay& ray) {
    const bool merges = ray.mis && ray.mis->lightSampleMerges();  // x lies two vertices beyond the photon
    if (ray.unweighted && !merges) return 1;
    const MediumLight* light = scene.lightOf(&medium);
    if (!light) return 1;
    const float pick = scene.lightSampler.probability(light);
    const float d2 = lengthSquared(x - ray.from);
    const EmissionDensity density = light->densityAt(x, c);
    BackwardPathMis atX;  // the path's half, arrived at x
    if (merges) {
        atX = *ray.mis;
        atX.arrive(std::sqrt(double(d2)), density.cosine, false);
    }
    return emissionWeight(ray.directionPdf, ray.unweighted, pick, pick * MediumLight::pdfLi(density, d2), density, merges ? &atX : nullptr);
}

}  // namespace spbpm
