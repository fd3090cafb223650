#include "textures/bitmap_texture.h"
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>
#include "core/scene_node.h"

namespace spbpm {
namespace {

/// The decoded images by (file, raw), shared by every texture that reads one
/// (Mitsuba's scenes often name one file in several BSDFs), while any holds it.
std::shared_ptr<const RgbImage> sharedImage(const std::string& path, bool raw) {
    static std::mutex mutex;
    static std::map<std::pair<std::string, bool>, std::weak_ptr<const RgbImage>> cache;
    const std::lock_guard<std::mutex> lock(mutex);
    std::weak_ptr<const RgbImage>& entry = cache[{path, raw}];
    if (auto image = entry.lock()) return image;
    auto image = std::make_shared<const RgbImage>(readRgbImage(path, raw));
    entry = image;
    return image;
}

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
    const std::string path = node.resolvePath(node.getString("filename"));
    const bool raw = node.getBool("raw", false);
    std::shared_ptr<const RgbImage> image;
    try {
        image = sharedImage(path, raw);
    } catch (const std::runtime_error& e) {
        node.failAt("filename", e.what());
    }
    for (int y = 0; y < image->height; ++y)
        for (int x = 0; x < image->width; ++x)
            if (const Rgb c = image->at(x, y); std::min({c.r, c.g, c.b}) < range.lo || std::max({c.r, c.g, c.b}) > range.hi) {
                std::ostringstream s;
                s << "texel (" << x << ", " << y << ") of '" << path << "' is (" << c.r << ", " << c.g << ", " << c.b
                  << "): every value must lie in [" << range.lo << ", " << range.hi << "]";
                node.failAt("filename", s.str());
            }
    const auto filter = node.getEnum("filter_type", Filter::Bilinear, kFilterNames);
    const auto wrap = node.getEnum("wrap_mode", Wrap::Repeat, kWrapNames);
    const Transform toUv = node.getTransform("to_uv");
    node.finish();
    return std::make_shared<BitmapTexture>(std::move(image), filter, wrap, toUv);
}

Rgb BitmapTexture::texel(int64_t x, int64_t y) const {
    return image_->at(int(wrapped(x, image_->width, wrap_)), int(wrapped(y, image_->height, wrap_)));
}

Rgb BitmapTexture::eval(Vec2 uv) const {
    const Vec3 st = toUv_.point({uv.x, uv.y, 0});
    const float x = st.x * float(image_->width), y = st.y * float(image_->height);
    if (filter_ == Filter::Nearest) return texel(floorIndex(x), floorIndex(y));
    // texel (i, j) is centred at (i + 1/2, j + 1/2)
    const int64_t x0 = floorIndex(x - 0.5f), y0 = floorIndex(y - 0.5f);
    const float fx = std::clamp(x - 0.5f - float(x0), 0.0f, 1.0f), fy = std::clamp(y - 0.5f - float(y0), 0.0f, 1.0f);
    const Rgb top = texel(x0, y0) * (1 - fx) + texel(x0 + 1, y0) * fx;
    const Rgb bottom = texel(x0, y0 + 1) * (1 - fx) + texel(x0 + 1, y0 + 1) * fx;
    return top * (1 - fy) + bottom * fy;
}

}  // namespace spbpm
