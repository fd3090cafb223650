#include "materials/smooth_plastic.h"
#include "core/frame.h"
#include "core/scene_node.h"
#include "core/warp.h"
#include "materials/fresnel.h"

namespace spbpm {

SmoothPlastic::SmoothPlastic(const PlasticLayers& layers, bool oneSided)
    : layers_(layers), oneSided_(oneSided), internalReflectance_(fresnelDiffuseReflectance(1 / layers.eta)),
      specularWeight_(layers.specularWeight()) {}

// Keys of the `plastic` material:
// | key                  | default | range         | meaning                                               |
// |----------------------|---------|---------------|-------------------------------------------------------|
// | ior                  | 1.49    | [0.001, 1000] | the coat's index of refraction (polypropylene)        |
// | ext_ior              | 1       | [0.001, 1000] | the index outside; must differ from ior               |
// | diffuse_reflectance  | 0.5     | [0, 1]        | a colour or texture: the base's reflectance           |
// | specular_reflectance | 1       | [0, 1]        | a colour or texture multiplying the coat's reflection |
// | nonlinear            | false   | true, false   | the base's colour also darkens its internal bounces (Mitsuba's) |
// | one_sided            | false   | true, false   | black from the back (as Mitsuba's)                    |
std::unique_ptr<Material> SmoothPlastic::create(const SceneNode& node) {
    const PlasticLayers layers = PlasticLayers::read(node);
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<SmoothPlastic>(layers, oneSided);
}

float SmoothPlastic::cosineOut(const SurfaceHit& hit, Vec3 wo) const {
    if (oneSided_ && seenFromBack(hit, wo)) return 0;
    return std::abs(dot(wo, hit.ns));
}

MixedMaterial::Parts SmoothPlastic::partsAt(const SurfaceHit& hit, Vec3 wo) const {
    const float c = cosineOut(hit, wo);
    const float F = c > 0 ? fresnelDielectric(c, layers_.eta) : 0;
    const float coat = F * specularWeight_, base = (1 - F) * (1 - specularWeight_);
    const float p = coat + base > 0 ? coat / (coat + base) : 0;
    return {WeightedPart{&coat_, p, F}, WeightedPart{&base_, 1 - p, 1 - F}};
}

std::optional<BsdfSample> SmoothPlastic::Coat::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const {
    return BsdfSample{reflect(wo, hit.ns), plastic_.layers_.specular.eval(hit), 1, true};
}

Rgb SmoothPlastic::Base::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    if (!reflectsBetween(hit, wo, wi, plastic_.oneSided_)) return Rgb(0);
    const float through = 1 - fresnelDielectric(std::abs(dot(wi, hit.ns)), plastic_.layers_.eta);
    return plastic_.layers_.base(hit, plastic_.internalReflectance_) * through;
}

float SmoothPlastic::Base::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    return reflectsBetween(hit, wo, wi, plastic_.oneSided_) ? cosineHemispherePdf(std::abs(dot(wi, hit.ns))) : 0;
}

std::optional<BsdfSample> SmoothPlastic::Base::sample(const SurfaceHit& hit, Vec3 wo, float, Vec2 u, Transport) const {
    const Vec3 local = sampleCosineHemisphere(u);
    const Vec3 wi = Frame(faceForward(hit.ns, wo)).toWorld(local);
    if (!reflectsBetween(hit, wo, wi, plastic_.oneSided_) || local.z <= 0) return std::nullopt;
    return BsdfSample{wi, eval(hit, wo, wi) * (local.z / cosineHemispherePdf(local.z)), cosineHemispherePdf(local.z), false};
}

}  // namespace spbpm
