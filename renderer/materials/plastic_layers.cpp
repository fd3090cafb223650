#include "materials/plastic_layers.h"
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {

namespace {
float channelMean(Rgb c) { return (c.r + c.g + c.b) / 3; }
}  // namespace

PlasticLayers PlasticLayers::read(const SceneNode& node) {
    const double ior = node.getNumberIn("ior", 1.49, 1e-3, 1e3), extIor = node.getNumberIn("ext_ior", 1.0, 1e-3, 1e3);
    if (float(ior) == float(extIor)) node.failAt("ior", "the coat's index must differ from ext_ior's");
    return {float(ior) / float(extIor), readRgbTexture(node.optionalChild("diffuse_reflectance"), Rgb(0.5f), {0, 1}),
            readRgbTexture(node.optionalChild("specular_reflectance"), Rgb(1), {0, 1}), node.getBool("nonlinear", false)};
}

float PlasticLayers::specularWeight() const {
    const float s = channelMean(specular.mean()), d = channelMean(diffuse.mean());
    return s + d > 0 ? s / (s + d) : 0.5f;
}

Rgb PlasticLayers::base(const SurfaceHit& hit, float internalReflectance) const {
    const Rgb rho = diffuse.eval(hit), R(internalReflectance);
    const Rgb kept = Rgb(1) - (nonlinear ? rho * R : R);
    return Rgb(rho.r / kept.r, rho.g / kept.g, rho.b / kept.b) * (kInvPi / (eta * eta));
}

}  // namespace spbpm
