#include "output/png.h"

#include <OpenColorIO/OpenColorIO.h>
#include <png.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "output/atomic_file.h"

namespace OCIO = OCIO_NAMESPACE;

namespace spbpm {

namespace {

uint8_t toByte(float v) {
    if (!(v > 0)) return 0;  // also NaN
    if (v >= 1) return 255;
    return uint8_t(std::lround(v * 255.0f));
}

}  // namespace

FloatImage linearToDisplay(const FloatImage& linear, const std::string& ocioConfigPath) {
    try {
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(ocioConfigPath.c_str());
        config->validate();
        const char* display = config->getDefaultDisplay();
        OCIO::DisplayViewTransformRcPtr transform = OCIO::DisplayViewTransform::Create();
        transform->setSrc(OCIO::ROLE_SCENE_LINEAR);
        transform->setDisplay(display);
        transform->setView(config->getDefaultView(display));

        FloatImage out = linear;
        if (out.pixels.empty()) return out;
        // Rgb is three packed floats, so the pixels are an interleaved RGB buffer.
        static_assert(sizeof(Rgb) == 3 * sizeof(float));
        OCIO::PackedImageDesc desc(&out.pixels[0].r, out.width, out.height, 3);
        config->getProcessor(transform)->getDefaultCPUProcessor()->apply(desc);
        return out;
    } catch (const OCIO::Exception& e) {
        throw std::runtime_error("OpenColorIO config '" + ocioConfigPath + "': " + e.what());
    }
}

Rgb8Image toRgb8(const FloatImage& display) {
    Rgb8Image out{display.width, display.height, {}};
    out.bytes.reserve(display.pixels.size() * 3);
    for (const Rgb& p : display.pixels)
        for (int c = 0; c < 3; ++c) out.bytes.push_back(toByte(p[c]));
    return out;
}

std::string encodePng(const Rgb8Image& rgb) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(rgb.width);
    image.height = png_uint_32(rgb.height);
    image.format = PNG_FORMAT_RGB;  // 8-bit, tagged sRGB
    png_alloc_size_t size = 0;
    if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.bytes.data(), 0, nullptr))
        throw std::runtime_error(image.message);
    std::string bytes(size, '\0');
    if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, rgb.bytes.data(), 0, nullptr))
        throw std::runtime_error(image.message);
    bytes.resize(size);
    return bytes;
}

void writePng(const std::string& path, const FloatImage& linear, const std::string& ocioConfigPath) {
    try {
        if (linear.width <= 0 || linear.height <= 0 ||
            linear.pixels.size() != size_t(linear.width) * linear.height)
            throw std::runtime_error("image is empty or its pixel count does not match its size");
        writeTextFileAtomically(path, encodePng(toRgb8(linearToDisplay(linear, ocioConfigPath))));
    } catch (const std::exception& e) {
        throw std::runtime_error("cannot write PNG '" + path + "': " + e.what());
    }
}

}  // namespace spbpm
