// Mitsuba's `.vol` grid files, the format of its gridvolume plugin (from
// Mitsuba 0.6 on), little-endian:
//   "VOL", version byte 3, int32 encoding (1: float32, the only one Mitsuba 3
//   reads), int32 cells along x, y and z, int32 channels (1, 3 or 6),
//   float32 bounding box (xmin, ymin, zmin, xmax, ymax, zmax), then the values,
//   data[((z * ny + y) * nx + x) * channels + c].
#pragma once
#include <string>
#include <vector>
#include "core/vector.h"
#include "media/density_grid.h"

namespace spbpm {

struct VolFile {
    IndexCoord resolution{};
    int channels = 1;
    Vec3 boxLower, boxUpper;  // the file's bounding box (Mitsuba's use_grid_bbox)
    std::vector<float> values;
};

/// The most cells a .vol file may hold, as for an OpenVDB grid's dense copy.
constexpr int64_t kMaxVolCells = int64_t(1) << 28;

/// Reads a .vol file whole. Throws std::runtime_error "PATH: reason" for a file
/// that is missing, not a .vol file, of another version or encoding, of more than
/// kMaxVolCells cells, shorter or longer than its header says, or holding a
/// value or box coordinate that is NaN or infinite.
VolFile readVolFile(const std::string& path);

/// Writes one (encoding 1, version 3), for the tests and the scene generators.
void writeVolFile(const std::string& path, const VolFile& file);

}  // namespace spbpm
