#include "textures/image_file.h"
#include <dlfcn.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include "core/scene_node.h"
#include "textures/image_module.h"

namespace spbpm {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
    throw std::runtime_error("cannot read '" + path + "': " + reason);
}

/// The sRGB transfer function's inverse (IEC 61966-2-1).
float srgbToLinear(float v) {
    return v <= 0.04045f ? v / 12.92f : float(std::pow((double(v) + 0.055) / 1.055, 2.4));
}

/// The module's entry point, loaded once (image_module.h): from $SPBPM_IMAGE_MODULE
/// where set, else where the build put it.
ReadImageEntry readImageEntry() {
    static const ReadImageEntry entry = [] {
        const char* override = std::getenv("SPBPM_IMAGE_MODULE");
        const std::string module = override && *override ? override : SPBPM_IMAGE_MODULE;
        void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) throw std::runtime_error("cannot load the image reader " + module + ": " + dlerror());
        auto symbol = reinterpret_cast<ReadImageEntry>(dlsym(handle, kReadImageEntry));
        if (!symbol) throw std::runtime_error("the image reader " + module + " has no " + kReadImageEntry);
        return symbol;
    }();
    return entry;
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
    DecodedImage decoded;
    std::string reason;
    if (!readImageEntry()(path.c_str(), kMaxImageTexels, &decoded, &reason)) fail(path, reason);
    RgbImage image;
    image.width = decoded.width;
    image.height = decoded.height;
    image.texels = std::move(decoded.texels);
    const bool decode = !raw && !decoded.floatingPoint;
    for (Rgb& c : image.texels) {
        if (!decoded.colour) c = Rgb(c.r);
        if (!std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b)) fail(path, "a pixel is not a finite number");
        if (decode) c = Rgb(srgbToLinear(c.r), srgbToLinear(c.g), srgbToLinear(c.b));
    }
    return image;
}

}  // namespace spbpm
