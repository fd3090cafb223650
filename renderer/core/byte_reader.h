// Little-endian values read from a byte range, as binary scene files store them
// (Mitsuba's .serialized meshes and .vol grids). Reading past the range's end
// throws, so a count read from a damaged file can never run off its bytes.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace spbpm {

class ByteReader {
public:
    /// `endsEarly`: the message of the std::runtime_error thrown on a read past the end.
    ByteReader(const uint8_t* begin, size_t size, std::string endsEarly)
        : at_(begin), end_(begin + size), endsEarly_(std::move(endsEarly)) {}

    template <typename T>
    T read() {
        T value;
        take(&value, sizeof(T));
        if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
            auto* bytes = reinterpret_cast<uint8_t*>(&value);
            std::reverse(bytes, bytes + sizeof(T));
        }
        return value;
    }
    void skip(uint64_t bytes) {
        if (bytes > remaining()) throw std::runtime_error(endsEarly_);
        at_ += bytes;
    }
    uint64_t remaining() const { return uint64_t(end_ - at_); }

private:
    void take(void* out, size_t n) {
        if (n > remaining()) throw std::runtime_error(endsEarly_);
        std::memcpy(out, at_, n);
        at_ += n;
    }

    const uint8_t* at_;
    const uint8_t* end_;
    std::string endsEarly_;
};

}  // namespace spbpm
