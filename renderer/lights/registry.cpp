// The light registry: `type:` names under `lights:` to constructors.
#include <map>
#include "lights/infinite_lights.h"
#include "lights/point_lights.h"

namespace spbpm {

LightFactory findLightFactory(const std::string& type) {
    static const std::map<std::string, LightFactory> registry = {
        {"point", &PointLight::create},
        {"spot", &SpotLight::create},
        {"directional", &DirectionalLight::create},
        {"constant", &ConstantEnvironment::create},
    };
    auto it = registry.find(type);
    return it == registry.end() ? nullptr : it->second;
}

}  // namespace spbpm
