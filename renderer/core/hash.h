// FNV-1a, 64 bits: a stable hash of bytes (checksums and fingerprints written to
// files, which must read the same in every build and run).
#pragma once
#include <cstdint>
#include <string_view>

namespace spbpm {

inline uint64_t fnv1a(std::string_view bytes) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : bytes) h = (h ^ uint8_t(c)) * 0x100000001b3ULL;
    return h;
}

}  // namespace spbpm
