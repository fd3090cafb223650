#include "materials/thin_dielectric.h"
#include <cmath>
#include "core/scene_node.h"
#include "materials/fresnel.h"

namespace spbpm {

// Keys of the `thindielectric` material:
// | key                    | default | range         | meaning                                 |
// |------------------------|---------|---------------|-----------------------------------------|
// | ior                    | 1.5046  | [0.001, 1000] | index of refraction of the sheet        |
// | ext_ior                | 1       | [0.001, 1000] | index of refraction on both its sides   |
// | specular_reflectance   | 1       | [0, 1]        | a colour or texture multiplying the reflected light |
// | specular_transmittance | 1       | [0, 1]        | a colour or texture multiplying the light through   |
std::unique_ptr<Material> ThinDielectric::create(const SceneNode& node) {
    const DielectricInterface interface = DielectricInterface::read(node);
    node.finish();
    return std::make_unique<ThinDielectric>(interface);
}

float ThinDielectric::sheetReflectance(float cosTheta) const {
    const float r = fresnelDielectric(std::abs(cosTheta), interface_.eta);
    return r < 1 ? r + (1 - r) * (1 - r) * r / (1 - r * r) : 1;
}

std::optional<BsdfSample> ThinDielectric::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2, Transport) const {
    const float r = sheetReflectance(dot(wo, hit.ns));
    if (uLobe < r) return BsdfSample{reflect(wo, hit.ns), interface_.reflectance.eval(hit), r, true};
    return BsdfSample{-wo, interface_.transmittance.eval(hit), 1 - r, true};
}

}  // namespace spbpm
