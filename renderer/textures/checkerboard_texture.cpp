#include "textures/checkerboard_texture.h"
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `checkerboard` texture:
// | key    | default  | range     | meaning                                            |
// |--------|----------|-----------|----------------------------------------------------|
// | color0 | 0.4      | the key's | a colour: the squares at (0, 0) and (1/2, 1/2)     |
// | color1 | 0.2      | the key's | a colour: the other squares                        |
// | to_uv  | identity |           | a transform of (u, v, 0) applied before the lookup |
std::shared_ptr<const Texture> CheckerboardTexture::create(const SceneNode& node, ValueRange range) {
    const Rgb color0 = node.getRgbIn("color0", Rgb(0.4f), range.lo, range.hi);
    const Rgb color1 = node.getRgbIn("color1", Rgb(0.2f), range.lo, range.hi);
    const Transform toUv = node.getTransform("to_uv");
    node.finish();
    return std::make_shared<CheckerboardTexture>(color0, color1, toUv);
}

Rgb CheckerboardTexture::eval(Vec2 uv) const {
    const Vec3 st = toUv_.point({uv.x, uv.y, 0});
    const bool u = st.x - std::floor(st.x) > 0.5f, v = st.y - std::floor(st.y) > 0.5f;
    return u == v ? color0_ : color1_;
}

}  // namespace spbpm
