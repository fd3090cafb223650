// A linear float RGB image, the currency between the film, the writers and the
// accuracy metric.
#pragma once
#include <string>
#include <vector>
#include "core/rgb.h"

namespace spbpm {

struct FloatImage {
    int width = 0, height = 0;
    std::vector<Rgb> pixels;  // row-major, pixel (0, 0) top-left

    FloatImage() = default;
    FloatImage(int w, int h) : width(w), height(h), pixels(size_t(w) * h) {}
    Rgb& at(int x, int y) { return pixels[size_t(y) * width + x]; }
    const Rgb& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

/// One extra single-channel plane written beside the beauty, named as in the EXR
/// (for example "error.Y", or "direct.R").
struct NamedChannel {
    std::string name;
    std::vector<float> values;  // width * height, row-major
};

}  // namespace spbpm
