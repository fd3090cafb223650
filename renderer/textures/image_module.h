// The image reader's loadable module (image_module.cpp, around OpenImageIO).
// OpenImageIO brings some 260 libraries with it (codecs, GDAL, ...), which cost
// each process that links them 130 MB of resident memory before it reads
// anything; spbpm loads the module, and them, the first time a scene reads an
// image (image_file.cpp), so that scenes without images stay small.
#pragma once
#include <string>
#include <vector>
#include "core/rgb.h"

namespace spbpm {

/// What the module reads: R, G, B per texel (grey files in r), row 0 the top.
struct DecodedImage {
    int width = 0, height = 0;
    bool colour = false;         // three or more channels (else grey in r)
    bool floatingPoint = false;  // the file's values are floats (linear), not integers (sRGB-encoded)
    std::vector<Rgb> texels;
};

/// The module's one entry point: reads `path` whole, refusing more than
/// maxTexels; false with the reason in error.
using ReadImageEntry = bool (*)(const char* path, std::size_t maxTexels, DecodedImage* image, std::string* error);
inline constexpr const char* kReadImageEntry = "spbpm_read_image";

}  // namespace spbpm
