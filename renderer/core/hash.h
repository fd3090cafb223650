// FNV-1a, 64 bits: a stable hash of bytes (checksums and fingerprints written to
// files, which must read the same in every build and run); splitmix64's
// finalizer, which decorrelates nearby integers (random seeds).
#pragma once
#include <cstdint>
#include <string_view>

namespace spbpm {

inline uint64_t fnv1a(std::string_view bytes) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (char c : bytes) h = (h ^ uint8_t(c)) * 0x100000001b3ULL;
    return h;
}

/// splitmix64's finalizer: every input bit affects every output bit.
inline uint64_t splitmix64Finalizer(uint64_t v) {
    v = (v ^ (v >> 30)) * 0xbf58476d1ce4e5b9ULL;
    v = (v ^ (v >> 27)) * 0x94d049bb133111ebULL;
    return v ^ (v >> 31);
}

}  // namespace spbpm
