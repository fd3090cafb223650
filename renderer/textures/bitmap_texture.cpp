#include "textures/bitmap_texture.h"
#include <cmath>
#include "core/scene_node.h"

namespace spbpm {
namespace {

/// Index i of a row or column of n texels, wrapped into [0, n).
int64_t wrapped(int64_t i, int64_t n, BitmapTexture::Wrap wrap) {
    switch (wrap) {
        case BitmapTexture::Wrap::Repeat: return ((i % n) + n) % n;
        case BitmapTexture::Wrap::Clamp: return std::clamp<int64_t>(i, 0, n - 1);
        case BitmapTexture::Wrap::Mirror: {
            const int64_t j = ((i % (2 * n)) + 2 * n) % (2 * n);
            return j < n ? j : 2 * n - 1 - j;
        }
    }
    return 0;
}

/// floor(x) as an index; far-off or undefined coordinates land on some texel.
int64_t floorIndex(float x) {
    constexpr float kFar = 0x1p60f;
    return std::isfinite(x) ? int64_t(std::floor(std::clamp(x, -kFar, kFar))) : 0;
}

}  // namespace

// Keys of the `bitmap` texture:
// | key         | default  | range                 | meaning                                                        |
// |-------------|----------|-----------------------|----------------------------------------------------------------|
// | filename    | required |                       | the image: PNG, JPEG, OpenEXR, HDR, TIFF, ... (OpenImageIO)    |
// | filter_type | bilinear | bilinear, nearest     | between the four texels round uv, or the one it falls in       |
// | wrap_mode   | repeat   | repeat, mirror, clamp | what lies outside [0, 1]^2                                     |
// | raw         | false    | true, false           | take an 8- or 16-bit file's values as they are, not as sRGB    |
// | to_uv       | identity |                       | a transform of (u, v, 0) applied before the lookup             |
std::shared_ptr<const Texture> BitmapTexture::create(const SceneNode& node, ValueRange range) {
    std::shared_ptr<const RgbImage> image = loadImage(node, node.getBool("raw", false), range);
    const auto filter = node.getEnum("filter_type", Filter::Bilinear, kFilterNames);
    const auto wrap = node.getEnum("wrap_mode", Wrap::Repeat, kWrapNames);
    const Transform toUv = node.getTransform("to_uv");
    node.finish();
    return std::make_shared<BitmapTexture>(std::move(image), filter, wrap, toUv);
}

Rgb BitmapTexture::texel(int64_t x, int64_t y) const {
    return image_->at(int(wrapped(x, image_->width, wrap_)), int(wrapped(y, image_->height, wrap_)));
}

BitmapTexture::Footprint BitmapTexture::footprint(Vec2 uv) const {
    const Vec3 st = toUv_.point({uv.x, uv.y, 0});
    const float x = st.x * float(image_->width), y = st.y * float(image_->height);
    // texel (i, j) is centred at (i + 1/2, j + 1/2)
    const int64_t x0 = floorIndex(x - 0.5f), y0 = floorIndex(y - 0.5f);
    return {x0, y0, std::clamp(x - 0.5f - float(x0), 0.0f, 1.0f), std::clamp(y - 0.5f - float(y0), 0.0f, 1.0f)};
}

Rgb BitmapTexture::eval(Vec2 uv) const {
    if (filter_ == Filter::Nearest) {
        const Vec3 st = toUv_.point({uv.x, uv.y, 0});
        return texel(floorIndex(st.x * float(image_->width)), floorIndex(st.y * float(image_->height)));
    }
    const auto [x0, y0, fx, fy] = footprint(uv);
    const Rgb top = texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx;
    const Rgb bottom = texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx;
    return top * (1 - fy) + bottom * fy;
}

Vec2 BitmapTexture::luminanceGradient(Vec2 uv) const {
    if (filter_ == Filter::Nearest) return {};
    const auto [x0, y0, fx, fy] = footprint(uv);
    const float l00 = luminance(texel(x0, y0)), l10 = luminance(texel(x0 + 1, y0));
    const float l01 = luminance(texel(x0, y0 + 1)), l11 = luminance(texel(x0 + 1, y0 + 1));
    // per texel, then per unit of st, then through to_uv's linear part
    const float dx = ((l10 - l00) * (1 - fy) + (l11 - l01) * fy) * float(image_->width);
    const float dy = ((l01 - l00) * (1 - fx) + (l11 - l10) * fx) * float(image_->height);
    const Vec3 alongU = toUv_.vector({1, 0, 0}), alongV = toUv_.vector({0, 1, 0});
    return {dx * alongU.x + dy * alongU.y, dx * alongV.x + dy * alongV.y};
}

}  // namespace spbpm
