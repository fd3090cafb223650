// The texture registry, and the colour parameters that may be textures.
#include "textures/texture.h"
#include "core/registry.h"
#include "core/scene_node.h"
#include "textures/bitmap_texture.h"
#include "textures/checkerboard_texture.h"

namespace spbpm {

TextureFactory findTextureFactory(const std::string& type) {
    static const Registry<TextureFactory> registry = {
        {"bitmap", &BitmapTexture::create},
        {"checkerboard", &CheckerboardTexture::create},
    };
    return findFactory(registry, type);
}

RgbTexture readRgbTexture(const std::optional<SceneNode>& value, Rgb fallback, ValueRange range) {
    if (!value) return fallback;
    if (!value->isMap()) return value->asRgbIn(range.lo, range.hi);
    const std::string type = value->getString("type");
    const TextureFactory create = findTextureFactory(type);
    if (!create) value->failAt("type", "unknown texture type '" + type + "' (spbpm has bitmap and checkerboard)");
    return RgbTexture(create(*value, range));
}

}  // namespace spbpm
