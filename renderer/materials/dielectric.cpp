#include "materials/dielectric.h"
#include "materials/fresnel.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `dielectric` material:
// | key                    | default | range         | meaning                                            |
// |------------------------|---------|---------------|----------------------------------------------------|
// | ior                    | 1.5046  | [0.001, 1000] | index of refraction on the back side               |
// | ext_ior                | 1       | [0.001, 1000] | index of refraction on the front side              |
// | specular_reflectance   | 1       | [0, 1]        | extension: a colour or texture multiplying the reflected light |
// | specular_transmittance | 1       | [0, 1]        | extension: a colour or texture multiplying the refracted light |
std::unique_ptr<Material> Dielectric::create(const SceneNode& node) {
    const DielectricInterface interface = DielectricInterface::read(node);
    node.finish();
    return std::make_unique<Dielectric>(interface);
}

DielectricInterface DielectricInterface::read(const SceneNode& node) {
    const double ior = node.getNumberIn("ior", 1.5046, 1e-3, 1e3), extIor = node.getNumberIn("ext_ior", 1.0, 1e-3, 1e3);
    return {float(ior) / float(extIor), readRgbTexture(node.optionalChild("specular_reflectance"), Rgb(1), {0, 1}),
            readRgbTexture(node.optionalChild("specular_transmittance"), Rgb(1), {0, 1})};
}

std::optional<BsdfSample> Dielectric::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2,
                                             Transport mode) const {
    float cosO = dot(wo, hit.ns);
    float reflectance = fresnelDielectric(cosO, interface_.eta);
    if (uLobe < reflectance)
        return BsdfSample{reflect(wo, hit.ns), interface_.reflectance.eval(hit), reflectance, true};
    auto t = refract(wo, hit.ns, interface_.eta);
    if (!t) return std::nullopt;  // only reached by rounding: reflectance was 1
    float scale = mode == Transport::Radiance ? 1 / (t->etaRelative * t->etaRelative) : 1;
    return BsdfSample{t->wt, interface_.transmittance.eval(hit) * scale, 1 - reflectance, true};
}

}  // namespace spbpm
