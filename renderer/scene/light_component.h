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
#include <sstream>
#include <stdexcept>
#include <string>
#include "core/enum_names.h"
#include "core/rgb.h"

namespace spbpm {

enum class LightComponent : uint8_t { Direct, Indirect, Caustics, Volume };
inline constexpr int kLightComponents = 4;
inline constexpr EnumNames<LightComponent, kLightComponents> kLightComponentNames{
    {{{LightComponent::Direct, "direct"},
      {LightComponent::Indirect, "indirect"},
      {LightComponent::Caustics, "caustics"},
      {LightComponent::Volume, "volume"}}}};
inline std::string_view toString(LightComponent c) { return kLightComponentNames.name(c); }

/// A set of components (a bit per component).
struct Effects {
    uint8_t bits = (1 << kLightComponents) - 1;  // all of them

    static Effects none() { return Effects{0}; }
    /// The components a comma-separated list names ("direct,caustics");
    /// throws std::invalid_argument naming the first name that is none of them.
    static Effects parse(const std::string& commaList) {
        Effects e = none();
        std::stringstream names(commaList);
        for (std::string name; std::getline(names, name, ',');) {
            auto c = kLightComponentNames.find(name);
            if (!c) throw std::invalid_argument("must be a comma-separated list of " + kLightComponentNames.alternatives("and") + ", got '" + name + "'");
            e.add(*c);
        }
        return e;
    }
    bool has(LightComponent c) const { return bits & (1 << int(c)); }
    void add(LightComponent c) { bits = uint8_t(bits | 1 << int(c)); }
    bool operator==(const Effects&) const = default;
    /// Whether any light that forward rays carry (all but direct) is wanted.
    bool needsForwardRays() const { return has(LightComponent::Indirect) || has(LightComponent::Caustics) || has(LightComponent::Volume); }
    /// "direct, caustics"
    std::string names() const {
        std::string s;
        for (int c = 0; c < kLightComponents; ++c)
            if (has(LightComponent(c))) s += (s.empty() ? "" : ", ") + std::string(toString(LightComponent(c)));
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
