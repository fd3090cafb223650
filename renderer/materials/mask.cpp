#include "materials/mask.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `mask` material:
// | key     | default  | range  | meaning                                                |
// |---------|----------|--------|--------------------------------------------------------|
// | opacity | 0.5      | [0, 1] | a number or texture: where and how much the surface is there |
// | bsdf    | required | any    | the surface's material, a mapping as under `materials:` |
std::unique_ptr<Material> Mask::create(const SceneNode& node) {
    RgbTexture opacity = readRgbTexture(node.optionalChild("opacity"), Rgb(0.5f), {0, 1});
    std::unique_ptr<Material> bsdf = createMaterial(node.child("bsdf"));
    node.finish();
    return std::make_unique<Mask>(std::move(bsdf), std::move(opacity));
}

MixedMaterial::Parts Mask::partsAt(const SurfaceHit& hit, Vec3) const {
    const float o = opacity_.fractionAt(hit);
    return {WeightedPart{&hole_, 1 - o, 1 - o}, WeightedPart{bsdf_.get(), o, o}};
}

}  // namespace spbpm
