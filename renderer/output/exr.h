// OpenEXR output and input of linear float images.
#pragma once
#include <string>
#include <utility>
#include <vector>
#include "core/image.h"

namespace spbpm {

/// Writes float32 channels R, G, B (the beauty) plus one channel per `extra`,
/// named as given, ZIP-compressed, atomically. Each extra plane must hold
/// width * height values and no two channels may share a name.
/// Throws std::runtime_error naming `path` and the reason.
/// Header attributes beside the standard ones ("spbpm:version", ...).
struct ExrMetadata {
    std::vector<std::pair<std::string, std::string>> strings;
    std::vector<std::pair<std::string, double>> numbers;  // written as double attributes
};

void writeExr(const std::string& path, const FloatImage& beauty,
              const std::vector<NamedChannel>& extra = {}, const ExrMetadata& metadata = {});
/// The string, float and double attributes of an EXR's header (the standard ones included).
ExrMetadata readExrMetadata(const std::string& path);

/// Appends an RGB layer's planes LAYER.R, LAYER.G and LAYER.B (the EXR's
/// light components, "direct.R" ...) to channels.
void appendLayerChannels(std::vector<NamedChannel>& channels, const std::string& layer, const FloatImage& image);

/// Reads channels R, G and B (converted to float) of a scanline or tiled EXR,
/// or a layer's LAYER.R, LAYER.G and LAYER.B (a light component's: "indirect").
/// Throws std::runtime_error naming `path` and the reason, for a missing,
/// unreadable or corrupt file or one without all three channels.
FloatImage readExr(const std::string& path, const std::string& layer = "");

/// Every channel of an EXR, converted to float, in the file's (alphabetical) order.
struct ExrChannels {
    int width = 0, height = 0;
    std::vector<NamedChannel> channels;
};
/// Throws as readExr does.
ExrChannels readExrChannels(const std::string& path);

}  // namespace spbpm
