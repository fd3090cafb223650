// Display-referred PNG output through OpenColorIO.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "core/image.h"

namespace spbpm {

/// Converts scene-linear Rec.709 (the config's scene_linear role) to the config's
/// default display and view, pixel by pixel; values are not clamped.
/// Throws std::runtime_error naming the config and the reason.
FloatImage linearToDisplay(const FloatImage& linear, const std::string& ocioConfigPath);

/// 8-bit RGB pixels, row by row, top row first.
struct Rgb8Image {
    int width = 0, height = 0;
    std::vector<uint8_t> bytes;  // 3 * width * height
};

/// An image already in display values as bytes: round(255 * clamp(v, 0, 1)), NaN to 0.
Rgb8Image toRgb8(const FloatImage& display);

/// The PNG file's bytes of an 8-bit RGB image, tagged sRGB.
/// Throws std::runtime_error with libpng's reason.
std::string encodePng(const Rgb8Image& image);

/// Writes toRgb8(linearToDisplay(linear)) as a PNG, atomically.
/// Throws std::runtime_error naming `path` and the reason.
void writePng(const std::string& path, const FloatImage& linear, const std::string& ocioConfigPath);

}  // namespace spbpm
