#include "materials/normal_map.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `normalmap` material:
// | key                  | default  | range       | meaning                                                    |
// |----------------------|----------|-------------|------------------------------------------------------------|
// | normalmap            | required | [0, 1]      | a colour or texture (a bitmap `raw: true`): the normal (x, y, z) in the surface's frame, stored as (x + 1) / 2, ... |
// | bsdf                 | required | any         | the bent surface's material, a mapping as under `materials:` (of one part: not plastic, mask, a blend of a smooth BSDF, another map) |
// | mirrored_back        | false    | true, false | seen from the back, the front's bend mirrored through the surface (Mitsuba's twosided around the map) |
// | flip_invalid_normals | true     | true, false | a normal turned away from the view is mirrored towards it (Mitsuba's) |
// | shadow_terminator    | true     | true, false | the shadowing G of the bent normal (Mitsuba's use_shadowing_function) |
std::unique_ptr<Material> NormalMap::create(const SceneNode& node) {
    RgbTexture normals = readRgbTexture(node.child("normalmap"), Rgb(0.5f, 0.5f, 1), {0, 1});
    const Options options = Options::read(node);
    std::unique_ptr<Material> bsdf = createBendable(node.child("bsdf"), options);
    node.finish();
    return std::make_unique<NormalMap>(std::move(bsdf), std::move(normals), options);
}

Vec3 NormalMap::perturbation(const SurfaceHit& hit) const {
    const Rgb c = normals_.eval(hit);
    return {2 * c.r - 1, 2 * c.g - 1, 2 * c.b - 1};
}

}  // namespace spbpm
