#include "materials/rough_dielectric.h"
#include <cmath>
#include "core/scene_node.h"
#include "materials/fresnel.h"

namespace spbpm {

// Keys of the `roughdielectric` material:
// | key                    | default  | range         | meaning                                          |
// |------------------------|----------|---------------|--------------------------------------------------|
// | distribution           | beckmann | beckmann, ggx | the microfacet normal distribution               |
// | alpha                  | 0.1      | [0, 4]        | its roughness (the RMS slope for Beckmann), or a texture of it; at least 1e-4 |
// | alpha_u                | 0.1      | [0, 4]        | instead of alpha: the roughness along the surface's u direction, a number or texture |
// | alpha_v                | 0.1      | [0, 4]        | with alpha_u: the roughness along v              |
// | ior                    | 1.5046   | [0.001, 1000] | index of refraction on the back side             |
// | ext_ior                | 1        | [0.001, 1000] | index of refraction on the front side            |
// | specular_reflectance   | 1        | [0, 1]        | a colour or texture multiplying the reflected light |
// | specular_transmittance | 1        | [0, 1]        | a colour or texture multiplying the refracted light |
std::unique_ptr<Material> RoughDielectric::create(const SceneNode& node) {
    Roughness roughness = Roughness::read(node);
    const DielectricInterface interface = DielectricInterface::read(node);
    node.finish();
    return std::make_unique<RoughDielectric>(std::move(roughness), interface);
}

std::optional<RoughDielectric::HalfVector> RoughDielectric::halfVector(const SurfaceHit& hit, Vec3 o, Vec3 i, Vec3 wo,
                                                                        Vec3 wi) const {
    const bool reflection = o.z * i.z > 0;
    // The geometric surface must agree: no reflection through it, no refraction off it.
    if (!(o.z != 0 && i.z != 0) || (dot(wo, hit.ng) * dot(wi, hit.ng) > 0) != reflection) return std::nullopt;
    const float eta = reflection ? 1 : o.z > 0 ? interface_.eta : 1 / interface_.eta;
    Vec3 m = normalize(o + i * eta);
    if (m.z < 0) m = -m;
    // Each direction on its own side of the microfacet.
    if (!(dot(o, m) * o.z > 0) || !(dot(i, m) * i.z > 0) || !(m.z > 0)) return std::nullopt;
    return HalfVector{m, reflection, eta};
}

float RoughDielectric::lobePdf(const MicrofacetDistribution& distribution, Vec3 o, Vec3 i, const HalfVector& h, float fresnel) {
    const float visible = distribution.pdfVisible(o.z > 0 ? o : -o, h.m);
    if (h.reflection) return fresnel * visible / (4 * std::abs(dot(i, h.m)));
    const float denominator = dot(o, h.m) + h.eta * dot(i, h.m);
    return (1 - fresnel) * visible * h.eta * h.eta * std::abs(dot(i, h.m)) / (denominator * denominator);
}

Rgb RoughDielectric::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const Frame frame = frameAt(hit, hit.ns);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo), i = frame.toLocal(wi);
    const auto h = halfVector(hit, o, i, wo, wi);
    if (!h) return Rgb(0);
    const float F = fresnelDielectric(dot(o, h->m), interface_.eta);
    const float DG = distribution.D(h->m) * distribution.G(o, i, h->m), cosines = std::abs(o.z * i.z);
    if (h->reflection) return interface_.reflectance.eval(hit) * (F * DG / (4 * cosines));
    const float denominator = dot(o, h->m) + h->eta * dot(i, h->m);
    return interface_.transmittance.eval(hit) *
           ((1 - F) * DG * std::abs(dot(o, h->m) * dot(i, h->m)) / (cosines * denominator * denominator));
}

float RoughDielectric::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const Frame frame = frameAt(hit, hit.ns);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo), i = frame.toLocal(wi);
    const auto h = halfVector(hit, o, i, wo, wi);
    return h ? lobePdf(distribution, o, i, *h, fresnelDielectric(dot(o, h->m), interface_.eta)) : 0;
}

std::optional<BsdfSample> RoughDielectric::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u,
                                                  Transport mode) const {
    const Frame frame = frameAt(hit, hit.ns);
    const MicrofacetDistribution distribution = distributionAt(hit);
    const Vec3 o = frame.toLocal(wo);
    if (o.z == 0) return std::nullopt;
    const Vec3 m = distribution.sampleVisible(o.z > 0 ? o : -o, u);
    const float F = fresnelDielectric(dot(o, m), interface_.eta);
    const bool reflection = uLobe < F;
    Vec3 i;
    float weight = 1;
    if (reflection) {
        i = reflect(o, m);
    } else {
        auto t = refract(o, m, interface_.eta);
        if (!t) return std::nullopt;  // only reached by rounding: F was 1
        i = t->wt;
        if (mode == Transport::Radiance) weight = 1 / (t->etaRelative * t->etaRelative);
    }
    const Vec3 wi = frame.toWorld(i);
    const auto h = halfVector(hit, o, i, wo, wi);
    if (!h || h->reflection != reflection) return std::nullopt;
    // f |cos_i| / pdf = G1(wi, m) for either lobe (as for the rough conductor)
    const Rgb colour = (reflection ? interface_.reflectance : interface_.transmittance).eval(hit);
    return BsdfSample{wi, colour * (weight * distribution.G1(i, m)), lobePdf(distribution, o, i, *h, F), false};
}

}  // namespace spbpm
