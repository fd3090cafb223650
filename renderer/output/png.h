// Display-referred PNG output through OpenColorIO.
#pragma once
#include <string>
#include "core/image.h"

namespace spbpm {

/// Converts scene-linear Rec.709 (the config's scene_linear role) to the config's
/// default display and view, pixel by pixel; values are not clamped.
/// Throws std::runtime_error naming the config and the reason.
FloatImage linearToDisplay(const FloatImage& linear, const std::string& ocioConfigPath);

/// Writes linearToDisplay(linear) as an 8-bit RGB PNG, atomically:
/// byte = round(255 * clamp(v, 0, 1)), NaN to 0.
/// Throws std::runtime_error naming `path` and the reason.
void writePng(const std::string& path, const FloatImage& linear, const std::string& ocioConfigPath);

}  // namespace spbpm
