#include "materials/blend_bsdf.h"
#include "core/scene_node.h"
#include "core/warp.h"

namespace spbpm {

namespace {

/// Refuses, at its `type`, a material that cannot be one of two BSDFs blended
/// by their mixture's density: one must reflect, without delta lobes, and be
/// sampled alike for radiance and importance (a refracting one weighs them
/// apart, by 1 / eta^2; a normal map draws a forward ray's view by another density).
void requireBlendsByDensity(const SceneNode& material, const Material& m) {
    const std::string type = material.getString("type");
    if ((m.kind() == Material::Kind::Diffuse || m.kind() == Material::Kind::Glossy) && type != "roughdielectric" &&
        type != "normalmap")
        return;
    material.failAt("type", "spbpm blends two BSDFs with lobes of a density only if both reflect without delta lobes "
                            "(diffuse, roughconductor, roughplastic, blendbsdf), not '" + type + "'; the other may be smooth or null");
}

}  // namespace

BlendBsdf::BlendBsdf(std::unique_ptr<Material> first, std::unique_ptr<Material> second, RgbTexture weight)
    : bsdfs_{std::move(first), std::move(second)}, weight_(std::move(weight)) {
    const bool lambertian = bsdfs_[0]->kind() == Kind::Diffuse && bsdfs_[1]->kind() == Kind::Diffuse;
    kind_ = lambertian ? Kind::Diffuse : Kind::Glossy;
}

// Keys of the `blendbsdf` material:
// | key    | default  | range  | meaning                                                              |
// |--------|----------|--------|----------------------------------------------------------------------|
// | weight | 0.5      | [0, 1] | a number or texture: how much of the second BSDF                     |
// | bsdfs  | required | two    | the two materials, each a mapping as under `materials:` |
std::unique_ptr<Material> BlendBsdf::create(const SceneNode& node) {
    const RgbTexture weight = readRgbTexture(node.optionalChild("weight"), Rgb(0.5f), {0, 1});
    const auto list = node.child("bsdfs");
    const std::vector<SceneNode> children = list.elements();
    if (children.size() != 2) list.fail("a blend takes exactly two BSDFs");
    std::unique_ptr<Material> bsdfs[2] = {createMaterial(children[0]), createMaterial(children[1])};
    node.finish();
    for (int k : {0, 1})
        if (!hasDensity(*bsdfs[k]))
            return std::make_unique<DeltaBlend>(std::move(bsdfs[k]), std::move(bsdfs[1 - k]), weight, k == 1);
    for (int k : {0, 1}) requireBlendsByDensity(children[size_t(k)], *bsdfs[k]);
    return std::make_unique<BlendBsdf>(std::move(bsdfs[0]), std::move(bsdfs[1]), weight);
}

MixedMaterial::Parts DeltaBlend::partsAt(const SurfaceHit& hit, Vec3) const {
    const float w = weight_.fractionAt(hit), delta = deltaIsSecond_ ? w : 1 - w;
    return {WeightedPart{delta_.get(), delta, delta}, WeightedPart{other_.get(), 1 - delta, 1 - delta}};
}

float BlendBsdf::weightAt(const SurfaceHit& hit) const { return weight_.fractionAt(hit); }

Rgb BlendBsdf::eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const float w = weightAt(hit);
    return bsdfs_[0]->eval(hit, wo, wi) * (1 - w) + bsdfs_[1]->eval(hit, wo, wi) * w;
}

float BlendBsdf::pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const {
    const float w = weightAt(hit);
    return bsdfs_[0]->pdf(hit, wo, wi) * (1 - w) + bsdfs_[1]->pdf(hit, wo, wi) * w;
}

std::optional<BsdfSample> BlendBsdf::sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const {
    const float w = weightAt(hit);
    const bool second = chooseFirst(w, uLobe);  // the second BSDF with probability w
    auto s = bsdfs_[second ? 1 : 0]->sample(hit, wo, uLobe, u, mode);
    if (!s) return std::nullopt;
    const float pdf = this->pdf(hit, wo, s->wi);
    if (!(pdf > 0)) return std::nullopt;
    const Rgb f = eval(hit, wo, s->wi);
    return BsdfSample{s->wi, f * (std::abs(dot(s->wi, hit.ns)) / pdf), pdf, false};
}

}  // namespace spbpm
