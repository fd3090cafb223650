// Image files read through OpenImageIO (PNG, JPEG, OpenEXR, Radiance HDR, TIFF
// and the rest of its formats) as linear RGB: what textures and environment
// maps look up.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>
#include "core/rgb.h"

namespace spbpm {

class SceneNode;

/// The bounds an image's every value must keep: a reflectance's [0, 1], say.
struct ValueRange {
    float lo, hi;
};

struct RgbImage {
    int width = 0, height = 0;
    std::vector<Rgb> texels;  // row by row, row 0 the image's top
    Rgb at(int x, int y) const { return texels[size_t(y) * size_t(width) + size_t(x)]; }
};

/// The mean of its texels (summed in double), and the smallest texel luminance.
Rgb meanOf(const RgbImage& image);
float minimumLuminanceOf(const RgbImage& image);

/// The most texels an image may have: 2^27 (16384 x 8192), 1.5 GiB as linear RGB.
inline constexpr size_t kMaxImageTexels = size_t(1) << 27;

/// Reads an image as linear RGB, as Mitsuba reads a bitmap: integer files (8 and
/// 16 bits: PNG, JPEG) hold sRGB-encoded values, decoded here unless raw;
/// floating-point ones (EXR, HDR) are linear already. One channel is grey, two
/// are grey and alpha, three or more begin with R, G and B; alpha is dropped.
/// Throws std::runtime_error "cannot read 'PATH': REASON" on anything unusable.
RgbImage readRgbImage(const std::string& path, bool raw);

/// The image a scene object names by its `filename` key (relative to its file),
/// every texel within range; an error names the file, the key and the first
/// texel outside. One decoded image (of a file, raw or not) is shared by every
/// object that reads it while any holds it: Mitsuba's scenes often name one
/// file in several places.
std::shared_ptr<const RgbImage> loadImage(const SceneNode& node, bool raw, ValueRange range);

}  // namespace spbpm
