#include "materials/blend_bsdf.h"
#include <algorithm>
#include "core/scene_node.h"

namespace spbpm {

namespace {

/// One of the two materials, by its own `type` through the registry: one that
/// reflects, without delta lobes (a refracting one would weigh radiance and
/// flux apart, by 1 / eta^2).
std::unique_ptr<Material> blendedMaterial(const SceneNode& material) {
    const std::string type = material.getString("type");
    const MaterialFactory create = findMaterialFactory(type);
    if (!create) material.failAt("type", "unknown material type '" + type + "'");
    std::unique_ptr<Material> m = create(material);
    if (m->kind() == Material::Kind::Specular || m->kind() == Material::Kind::Null || type == "roughdielectric")
        material.failAt("type", "spbpm blends reflecting BSDFs without delta lobes (diffuse, roughconductor, roughplastic, "
                                "blendbsdf), not '" + type + "'");
    return m;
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
// | bsdfs  | required | two    | the two materials, each a mapping as under `materials:`, without delta lobes |
std::unique_ptr<Material> BlendBsdf::create(const SceneNode& node) {
    const RgbTexture weight = readRgbTexture(node.optionalChild("weight"), Rgb(0.5f), {0, 1});
    const auto list = node.child("bsdfs");
    const std::vector<SceneNode> children = list.elements();
    if (children.size() != 2) list.fail("a blend takes exactly two BSDFs");
    std::unique_ptr<Material> bsdfs[2] = {blendedMaterial(children[0]), blendedMaterial(children[1])};
    node.finish();
    return std::make_unique<BlendBsdf>(std::move(bsdfs[0]), std::move(bsdfs[1]), weight);
}

float BlendBsdf::weightAt(const SurfaceHit& hit) const { return std::clamp(luminance(weight_.eval(hit)), 0.0f, 1.0f); }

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
    const bool second = uLobe < w;
    const float uInner = second ? uLobe / w : (uLobe - w) / (1 - w);  // a fresh number for the chosen BSDF's own lobes
    auto s = bsdfs_[second ? 1 : 0]->sample(hit, wo, std::min(uInner, 0x1.fffffep-1f), u, mode);
    if (!s) return std::nullopt;
    const float pdf = this->pdf(hit, wo, s->wi);
    if (!(pdf > 0)) return std::nullopt;
    const Rgb f = eval(hit, wo, s->wi);
    return BsdfSample{s->wi, f * (std::abs(dot(s->wi, hit.ns)) / pdf), pdf, false};
}

}  // namespace spbpm
