#include "media/vol_file.h"
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include "core/byte_reader.h"

namespace spbpm {
namespace {

constexpr size_t kHeaderBytes = 48;

[[noreturn]] void failVol(const std::string& path, const std::string& reason) {
    throw std::runtime_error(path + ": " + reason);
}

std::vector<uint8_t> readBytes(const std::string& path) {
    std::error_code error;
    if (!std::filesystem::exists(path, error)) failVol(path, "no such file");
    if (!std::filesystem::is_regular_file(path, error)) failVol(path, "not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) failVol(path, "cannot open the file");
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The header's resolution and channels, checked against the bytes that follow.
void readShape(ByteReader& in, const std::string& path, VolFile& vol) {
    for (int a = 0; a < 3; ++a) vol.resolution[a] = in.read<int32_t>();
    vol.channels = in.read<int32_t>();
    const IndexCoord& r = vol.resolution;
    if (r[0] <= 0 || r[1] <= 0 || r[2] <= 0)
        failVol(path, "its resolution " + std::to_string(r[0]) + " x " + std::to_string(r[1]) + " x " +
                          std::to_string(r[2]) + " is not positive");
    if (vol.channels != 1 && vol.channels != 3 && vol.channels != 6)
        failVol(path, "it has " + std::to_string(vol.channels) + " channels (a .vol file has 1, 3 or 6)");
    const int64_t slice = int64_t(r[0]) * r[1];  // < 2^62; and slice * r[2] < 2^59 once slice <= 2^28
    if (slice > kMaxVolCells || slice * r[2] > kMaxVolCells)
        failVol(path, "its " + std::to_string(r[0]) + " x " + std::to_string(r[1]) + " x " + std::to_string(r[2]) +
                          " cells are more than 2^28, the most spbpm holds");
    const uint64_t bytes = uint64_t(slice * r[2]) * uint64_t(vol.channels) * sizeof(float);
    const uint64_t left = in.remaining() - 6 * sizeof(float);
    if (left != bytes)
        failVol(path, "its header promises " + std::to_string(bytes) + " bytes of values, the file holds " +
                          std::to_string(left) + (left < bytes ? " (truncated?)" : ""));
}

}  // namespace

VolFile readVolFile(const std::string& path) {
    const std::vector<uint8_t> bytes = readBytes(path);
    if (bytes.size() < kHeaderBytes) failVol(path, "it is too short for a .vol file (" + std::to_string(bytes.size()) + " bytes)");
    ByteReader in(bytes.data(), bytes.size(), path + ": the file ends early");
    if (in.read<char>() != 'V' || in.read<char>() != 'O' || in.read<char>() != 'L')
        failVol(path, "it is not a .vol file (it does not begin with 'VOL')");
    if (const int version = in.read<uint8_t>(); version != 3)
        failVol(path, "it is a .vol file of version " + std::to_string(version) + " (spbpm, as Mitsuba 3, reads 3)");
    if (const int32_t encoding = in.read<int32_t>(); encoding != 1)
        failVol(path, "its encoding is " + std::to_string(encoding) + " (spbpm, as Mitsuba 3, reads 1: float32)");
    VolFile vol;
    readShape(in, path, vol);
    float box[6];
    for (float& b : box)
        if (!std::isfinite(b = in.read<float>())) failVol(path, "its bounding box is not finite");
    vol.boxLower = {box[0], box[1], box[2]};
    vol.boxUpper = {box[3], box[4], box[5]};
    vol.values.resize(in.remaining() / sizeof(float));
    for (float& v : vol.values)
        if (!std::isfinite(v = in.read<float>()))
            failVol(path, "value " + std::to_string(&v - vol.values.data()) + " is not a finite number");
    return vol;
}

void writeVolFile(const std::string& path, const VolFile& vol) {
    const int64_t cells = int64_t(vol.resolution[0]) * vol.resolution[1] * vol.resolution[2];
    if (vol.values.size() != size_t(cells * vol.channels))
        throw std::invalid_argument(path + ": the values do not fill the resolution and channels");
    std::ofstream out(path, std::ios::binary);
    auto put = [&](const auto& value) { out.write(reinterpret_cast<const char*>(&value), sizeof value); };
    static_assert(std::endian::native == std::endian::little, "writeVolFile writes the host's byte order");
    out.write("VOL\x03", 4);
    put(int32_t(1));
    for (int r : vol.resolution) put(int32_t(r));
    put(int32_t(vol.channels));
    for (Vec3 corner : {vol.boxLower, vol.boxUpper}) {
        put(corner.x);
        put(corner.y);
        put(corner.z);
    }
    out.write(reinterpret_cast<const char*>(vol.values.data()), std::streamsize(vol.values.size() * sizeof(float)));
    if (!out) throw std::runtime_error(path + ": cannot write the file");
}

}  // namespace spbpm
