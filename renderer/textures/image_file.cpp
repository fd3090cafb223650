#include "textures/image_file.h"
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include "core/scene_node.h"

namespace spbpm {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw std::runtime_error("cannot read '" + path + "': " + reason);
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
float srgbToLinear(float v) {
    return v <= 0.04045f ? v / 12.92f : float(std::pow((double(v) + 0.055) / 1.055, 2.4));
}

/// The decoded images by (file, raw), while any holds them.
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

}  // namespace

std::shared_ptr<const RgbImage> loadImage(const SceneNode& node, bool raw, ValueRange range) {
    const std::string path = node.resolvePath(node.getString("filename"));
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
    return image;
}

Rgb meanOf(const RgbImage& image) {
    double sum[3] = {0, 0, 0};
    for (const Rgb& c : image.texels) {
        sum[0] += c.r;
        sum[1] += c.g;
        sum[2] += c.b;
    }
    const auto n = double(std::max<size_t>(image.texels.size(), 1));
    return {float(sum[0] / n), float(sum[1] / n), float(sum[2] / n)};
}

float minimumLuminanceOf(const RgbImage& image) {
    float least = INFINITY;
    for (const Rgb& c : image.texels) least = std::min(least, luminance(c));
    return least;
}

RgbImage readRgbImage(const std::string& path, bool raw) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error)) fail(path, "no such file");
    auto in = OIIO::ImageInput::open(path);
    if (!in) fail(path, OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) fail(path, "it holds no pixels");
    const size_t count = size_t(spec.width) * size_t(spec.height);
    if (count > kMaxImageTexels) fail(path, "it has more than 2^27 pixels");
    RgbImage image;
    image.width = spec.width;
    image.height = spec.height;
    image.texels.resize(count);
    // R, G and B straight into the texels (Rgb is three floats); grey into its first
    // channel, then spread.
    static_assert(sizeof(Rgb) == 3 * sizeof(float));
    const bool colour = spec.nchannels >= 3;
    const OIIO::stride_t texel = sizeof(Rgb);
    if (!in->read_image(0, 0, 0, colour ? 3 : 1, OIIO::TypeDesc::FLOAT, image.texels.data(), texel)) fail(path, in->geterror());
    const bool decode = !raw && !spec.format.is_floating_point();
    for (Rgb& c : image.texels) {
        if (!colour) c = Rgb(c.r);
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b)) fail(path, "a pixel is not a finite number");
        if (decode) c = Rgb(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
    }
    return image;
}

}  // namespace spbpm
