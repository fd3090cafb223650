// The components of light that a render can compute separately, the "effects".
// They partition every light path x_0 (camera) ... x_k (light) by its vertices,
// so that the components sum to the whole image exactly. With D the first
// non-specular surface vertex seen from the camera (S: specular, M: a real
// collision in a medium):
//   volume    the path has an M vertex anywhere;
//   direct    otherwise E S* L (emission seen) and E S* D L (D lit straight from a light);
//   caustics  otherwise E S* D S+ L: light reaching D through specular vertices only;
//   indirect  otherwise: at least one more non-specular vertex between D and the light.
// SPBPM computes direct (and the volume light of a collision) on the backward
// path, and the rest from forward rays, classified by the vertices they met.
#pragma once
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include "core/rgb.h"

namespace spbpm {

enum class LightComponent : uint8_t { Direct, Indirect, Caustics, Volume };
inline constexpr int kLightComponents = 4;
inline constexpr std::array<const char*, kLightComponents> kLightComponentNames = {"direct", "indirect", "caustics", "volume"};

inline const char* toString(LightComponent c) { return kLightComponentNames[size_t(c)]; }
inline std::optional<LightComponent> lightComponentNamed(const std::string& name) {
    for (int c = 0; c < kLightComponents; ++c)
        if (name == kLightComponentNames[size_t(c)]) return LightComponent(c);
    return std::nullopt;
}

/// A set of components (a bit per component).
struct Effects {
    uint8_t bits = (1 << kLightComponents) - 1;  // all of them

    static Effects none() { return Effects{0}; }
    bool has(LightComponent c) const { return bits & (1 << int(c)); }
    void add(LightComponent c) { bits = uint8_t(bits | 1 << int(c)); }
    bool operator==(const Effects&) const = default;
    /// Whether any light that forward rays carry (all but direct) is wanted.
    bool needsForwardRays() const { return has(LightComponent::Indirect) || has(LightComponent::Caustics) || has(LightComponent::Volume); }
    /// "direct, caustics"
    std::string names() const {
        std::string s;
        for (int c = 0; c < kLightComponents; ++c)
            if (has(LightComponent(c))) s += (s.empty() ? "" : ", ") + std::string(kLightComponentNames[size_t(c)]);
        return s.empty() ? "none" : s;
    }
};

/// One estimate split by component; the image is the sum.
struct ComponentRgb {
    std::array<Rgb, kLightComponents> c{};

    Rgb& operator[](LightComponent k) { return c[size_t(k)]; }
    const Rgb& operator[](LightComponent k) const { return c[size_t(k)]; }
    Rgb total() const { return c[0] + c[1] + c[2] + c[3]; }
};

/// The component of the light a forward path carries to a surface backward
/// photon, from what the path met since it left the light.
inline LightComponent forwardComponent(bool scatteredInMedium, bool nonSpecularBounce) {
    if (scatteredInMedium) return LightComponent::Volume;
    return nonSpecularBounce ? LightComponent::Indirect : LightComponent::Caustics;
}

}  // namespace spbpm
