#include "materials/diffuse.h"
#include "core/warp.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `diffuse` material:
// | key         | default | range       | meaning                                      |
// |-------------|---------|-------------|----------------------------------------------|
// | reflectance | 0.5     | [0, 1]      | a colour, or (extension) a texture: f = reflectance / pi |
// | one_sided   | false   | true, false | extension: black from the back (as Mitsuba's) |
std::unique_ptr<Material> Diffuse::create(const SceneNode& node) {
    RgbTexture rho = readRgbTexture(node.optionalChild("reflectance"), Rgb(0.5f), {0, 1});
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<Diffuse>(std::move(rho), oneSided);
}

Rgb Diffuse::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    return reflectsBetween(hit, wo, wi, oneSided_) ? reflectance_.eval(hit) * kInvPi : Rgb(0);
}

float Diffuse::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    return reflectsBetween(hit, wo, wi, oneSided_) ? cosineHemispherePdf(std::abs(dot(wi, hit.ns))) : 0;
}

std::optional<BsdfSample> Diffuse::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2 u, Transport) const {
    Vec3 n = faceForward(hit.ns, wo);
    Vec3 local = sampleCosineHemisphere(u);
    Vec3 wi = Frame(n).toWorld(local);
    if (!reflectsBetween(hit, wo, wi, oneSided_) || local.z <= 0) return std::nullopt;
    // f |cos| / pdf = (rho / pi) cos / (cos / pi) = rho
    return BsdfSample{wi, reflectance_.eval(hit), cosineHemispherePdf(local.z), false};
}

}  // namespace spbpm
