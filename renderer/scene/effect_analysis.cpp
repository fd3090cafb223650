#include "scene/effect_analysis.h"
#include "scene/scene.h"

namespace spbpm {

EffectAnalysis analyzeEffects(const Scene& scene) {
    int diffuse = 0, specular = 0;
    for (const Shape& shape : scene.shapes) {
        // A surface that keeps photons scatters non-specularly; one that passes
        // backward paths on (specular, near-specular, a mask's holes) makes
        // caustics. A smooth plastic does both.
        if (shape.material->keepsPhoton()) ++diffuse;
        if (shape.material->passesPaths()) ++specular;
    }
    const bool lit = !scene.lights.empty();
    auto count = [](size_t n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
    EffectAnalysis a;
    auto set = [&](LightComponent c, bool possible, std::string why) {
        if (possible) a.possible.add(c);
        a.reason[size_t(c)] = lit || c == LightComponent::Direct ? std::move(why) : "no light";
    };
    size_t emittingMedia = 0;
    for (const auto& light : scene.lights) emittingMedia += light->emittingMedium() ? 1 : 0;
    const std::string lights = count(scene.lights.size(), "light") +
                               (emittingMedia == 0   ? ""
                                : emittingMedia == 1 ? ", an emitting medium"
                                                     : ", " + std::to_string(emittingMedia) + " of them emitting media");
    set(LightComponent::Direct, lit, lit ? lights : "no light");
    set(LightComponent::Indirect, lit && diffuse > 0,
        diffuse > 0 ? count(size_t(diffuse), "non-specular surface") : "no non-specular surface");
    set(LightComponent::Caustics, lit && specular > 0 && diffuse > 0,
        specular == 0 ? "no specular surface"
        : diffuse == 0 ? "no non-specular surface to focus on"
                       : count(size_t(specular), "specular surface"));
    set(LightComponent::Volume, lit && scene.hasMedia(), scene.media.size() == 1 ? "1 medium" : scene.hasMedia() ? std::to_string(scene.media.size()) + " media" : "no medium");
    return a;
}

std::string describeEffects(const EffectAnalysis& analysis, Effects requested) {
    std::string on, off;
    for (int i = 0; i < kLightComponents; ++i) {
        const LightComponent c = LightComponent(i);
        const std::string why = !requested.has(c) ? "not asked for" : analysis.reason[size_t(i)];
        std::string& list = analysis.active(requested).has(c) ? on : off;
        list += (list.empty() ? "" : ", ") + std::string(toString(c)) + " (" + why + ")";
    }
    return "effects: " + (on.empty() ? std::string("none") : on) + (off.empty() ? "" : "; left out: " + off);
}

}  // namespace spbpm
