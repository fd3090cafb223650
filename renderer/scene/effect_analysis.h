// Which components of light (scene/light_component.h) a scene can
// produce at all, read from its lights, materials and media when it is loaded:
// a render computes only those, of the ones asked for, and says why.
#pragma once
#include <array>
#include <string>
#include "scene/light_component.h"

namespace spbpm {

class Scene;

struct EffectAnalysis {
    Effects possible = Effects::none();
    std::array<std::string, kLightComponents> reason;  // why each is possible, or not

    /// What a render computes: the components asked for that the scene can produce.
    Effects active(Effects requested) const { return Effects{uint8_t(possible.bits & requested.bits)}; }
};

/// direct: some light; indirect: light and a non-specular surface (a path can
/// meet a second one); caustics: light, a specular surface and a non-specular
/// one for it to focus on; volume: light and a medium.
EffectAnalysis analyzeEffects(const Scene& scene);

/// "effects: direct (1 light), indirect (6 non-specular surfaces); left out:
/// caustics (no specular surface), volume (not asked for)".
std::string describeEffects(const EffectAnalysis& analysis, Effects requested);

}  // namespace spbpm
