// The light registry: `type:` names under `lights:` to constructors.
#include "core/registry.h"
#include "lights/environment_map.h"
#include "lights/infinite_lights.h"
#include "lights/point_lights.h"

namespace spbpm {

LightFactory findLightFactory(const std::string& type) {
    static const Registry<LightFactory> registry = {
        {"point", &PointLight::create},
        {"spot", &SpotLight::create},
        {"directional", &DirectionalLight::create},
        {"constant", &ConstantEnvironment::create},
        {"envmap", &EnvironmentMap::create},
    };
    return findFactory(registry, type);
}

}  // namespace spbpm
