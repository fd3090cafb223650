// ForwardPass::trace, inline so that the deposit call compiles into the loop.
#pragma once
#include "integrators/common/media_tracing.h"
#include "integrators/common/integrator.h"
#include "integrators/common/path_mis.h"

namespace spbpm {

/// Forward-ray random streams sit above every pixel stream of the same iteration,
/// 2^34 of them for each synchronous group that traces rays in the iteration.
inline constexpr uint64_t kForwardStreamBase = uint64_t(1) << 40;
inline constexpr int kForwardStreamGroupShift = 34;

template <typename Deposit, typename DepositBeam>
void ForwardPass::trace(int64_t index, int group, uint64_t rayIndex, RayCounts& counts, Deposit&& deposit,
                        DepositBeam&& depositBeam) const {
    ++counts.forwardRays;
    if (scene_.lightSampler.empty()) return;
    Rng rng = rngFor(trace_.seed, index, kForwardStreamBase + (uint64_t(group) << kForwardStreamGroupShift) + rayIndex);
    float uLight = rng.uniform();
    auto [light, pick] = scene_.lightSampler.sample(uLight);
    // The direction's numbers first: the order GCC gave the arguments this call
    // had before, which keeps the random streams (and the images) of older builds.
    const Vec2 uDirection = {rng.uniform(), rng.uniform()}, uPosition = {rng.uniform(), rng.uniform()};
    // (A volume's point takes a third coordinate; other lights keep their random streams.)
    auto e = light->sampleEmission(uPosition, uDirection, {uLight, light->emittingMedium() ? rng.uniform() : 0.5f});
    if (!e) return;
    const std::optional<const Medium*> start = scene_.emissionMedium(*light, *e);
    if (!start) return;
    Rgb flux = e->flux / pick;  // Phi_0 = Le |cos| / (P(light) p(y_0) p(w_0))
    Ray ray{e->o, e->d};
    const Medium* medium = *start;
    const Effects effects = trace_.effects;
    const bool volume = effects.has(LightComponent::Volume);
    int scatterings = 0;
    ForwardRayMis mis;  // spbpm-mis only (weighMerges_)
    const float lightPick = pick;  // a structured binding, which clang's lambdas cannot capture
    // At the vertex reached at `distance` with |cos| cosIn (nonSpecular: light sampling reaches it).
    auto arrive = [&](float distance, float cosIn, bool nonSpecular) {
        if (!weighMerges_) return;
        if (scatterings == 0) mis.arriveFromLight(e->density, lightPick, double(distance) * distance, cosIn, nonSpecular);
        else mis.arrive(cosIn);
    };
    // What the path has met since the light: they decide the component of its
    // deposits (light_component.h), and end it once no deposit can be wanted.
    bool scatteredInMedium = false, nonSpecularBounce = false;
    for (int segments = 1; segments < trace_.maxDepth; ++segments) {
        const Rgb before = flux;
        // The pieces of this segment inside media go to the volume photons once the
        // ray has scattered: the first segment from the light is direct light.
        Scattering event = nextScattering(scene_, ray, medium, rng, flux, counts.forwardSegments,
                                          [&](const MediumPiece& piece) {
                                              if (volume && scatterings > 0 && piece.length > 0)
                                                  depositBeam(ForwardBeam{piece.a, piece.w, piece.length, piece.beta, segments,
                                                                          mis.alongSegment()});
                                          });
        if (event.kind == Scattering::Kind::Escaped) return;
        Vec3 wi = -ray.d;
        Rgb next;
        Vec3 wo;
        if (event.kind == Scattering::Kind::Medium) {
            if (!volume) return;  // all it carries from here on is volume light
            scatteredInMedium = true;
            arrive(event.distance, 1, true);
            // flux already holds the albedo; the phase function is sampled exactly.
            const PhaseFunction& phase = event.medium->phase();
            wo = phase.sample(wi, {rng.uniform(), rng.uniform()});
            if (weighMerges_) mis.scatter(phase.pdf(wi, wo), phase.pdf(wo, wi), 1);
            next = flux;
            ray = Ray{event.p, wo};
        } else {
            const SurfaceHit& hit = event.hit;
            const Material& material = *hit.shape->material;
            const LightComponent component = forwardComponent(scatteredInMedium, nonSpecularBounce);
            arrive(event.distance, std::abs(dot(hit.ng, wi)), !material.isSpecular());
            // Backward photons lie on the surfaces that keep them only.
            const bool photons = material.keepsPhoton();
            if (photons && scatterings > 0 && effects.has(component))
                deposit(ForwardHit{hit.p, faceForward(hit.ng, wi), wi, flux, segments, component, mis.atVertex()});
            auto s = material.sample(hit, wi, rng.uniform(), {rng.uniform(), rng.uniform()}, Transport::Importance);
            if (!s) return;
            // A bounce is non-specular by a lobe of a surface that keeps photons
            // (not a smooth plastic's mirror, not a mask's hole), as for backward paths.
            if (photons && !s->specular) {
                nonSpecularBounce = true;
                // Beyond a non-specular bounce only indirect and volume light remain.
                if (!effects.has(LightComponent::Indirect) && !volume) return;
            }
            // Flux transport with shading normals needs the adjoint correction
            // |wi . ns| |wo . ng| / (|wi . ng| |wo . ns|) (Veach 1997, 5.3).
            wo = s->wi;
            if (weighMerges_)
                mis.scatter(s->pdf, s->specular ? s->pdf : material.pdf(hit, wo, wi), std::abs(dot(hit.ng, wo)), s->specular);
            float correction = std::abs(dot(wi, hit.ns) * dot(wo, hit.ng)) / std::abs(dot(wi, hit.ng) * dot(wo, hit.ns));
            next = flux * s->weight * (std::isfinite(correction) ? correction : 0.0f);
            medium = scene_.mediumAcross(hit, wo, medium);
            ray = Ray{offsetOrigin(hit, wo), wo};
        }
        // Russian roulette that keeps the flux of surviving rays about constant
        // (over the whole step: tracking weights, albedo or BSDF).
        float survive = std::min(1.0f, luminance(next) / std::max(luminance(before), 1e-30f));
        if (!(survive > 0) || rng.uniform() >= survive) return;
        flux = next / survive;
        ++scatterings;
    }
}

}  // namespace spbpm
