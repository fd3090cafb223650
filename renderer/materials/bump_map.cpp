#include "materials/bump_map.h"
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {

namespace {

/// A height field: a bitmap (a checkerboard has no slopes to bump with).
RgbTexture readHeight(const SceneNode& node) {
    if (node.isMap() && node.has("type") && node.getString("type") == "checkerboard")
        node.failAt("type", "a checkerboard has no slopes to bump with: give a bitmap of heights");
    return readRgbTexture(node, Rgb(0), {-INFINITY, INFINITY});
}

}  // namespace

// Keys of the `bumpmap` material:
// | key                  | default  | range         | meaning                                                    |
// |----------------------|----------|---------------|------------------------------------------------------------|
// | height               | required | any           | a bitmap (usually `raw: true`) whose luminance is the height, in units of the texture coordinates |
// | scale                | 1        | [-1e6, 1e6]   | multiplies the height's slopes                             |
// | bsdf                 | required | any           | the bent surface's material, a mapping as under `materials:` (of one part: not plastic, mask, a blend of a smooth BSDF, another map) |
// | mirrored_back        | false    | true, false   | seen from the back, the front's bend mirrored through the surface (Mitsuba's twosided around the map) |
// | flip_invalid_normals | true     | true, false   | a normal turned away from the view is mirrored towards it (Mitsuba's) |
// | shadow_terminator    | true     | true, false   | the shadowing G of the bent normal (Mitsuba's use_shadowing_function) |
std::unique_ptr<Material> BumpMap::create(const SceneNode& node) {
    RgbTexture height = readHeight(node.child("height"));
    const auto scale = float(node.getNumberIn("scale", 1, -1e6, 1e6));
    const Options options = Options::read(node);
    std::unique_ptr<Material> bsdf = createBendable(node.child("bsdf"), options);
    node.finish();
    return std::make_unique<BumpMap>(std::move(bsdf), std::move(height), scale, options);
}

Vec3 BumpMap::perturbation(const SurfaceHit& hit) const {
    const Vec2 slope = height_.luminanceGradient(hit);
    const Vec3 n = hit.ns;
    const Vec3 dpdu = hit.dpdu + n * (scale_ * slope.x - dot(n, hit.dpdu));
    const Vec3 dpdv = hit.dpdv + n * (scale_ * slope.y - dot(n, hit.dpdv));
    Vec3 bent = cross(dpdu, dpdv);
    if (dot(bent, hit.ng) < 0) bent = -bent;
    return hit.tangentFrame(n).toLocal(bent);
}

}  // namespace spbpm
