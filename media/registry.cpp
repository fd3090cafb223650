// The media registry: `type:` names to constructors.
#include "core/registry.h"
#include "media/grid_medium.h"
#include "media/homogeneous_medium.h"
#include "core/scene_node.h"

namespace spbpm {

using MediumFactory = std::unique_ptr<Medium> (*)(const std::string&, const SceneNode&);

std::unique_ptr<Medium> createMedium(const std::string& name, const SceneNode& node) {
    static const Registry<MediumFactory> registry = {
        {"homogeneous", &HomogeneousMedium::create},
        {"vdb", &GridMedium::create},
        {"vol", &GridMedium::createVol},
    };
    std::string type = node.getString("type");
    MediumFactory factory = findFactory(registry, type);
    if (!factory) node.failAt("type", "unknown medium type '" + type + "' (homogeneous, vdb, vol)");
    return factory(name, node);
}

}  // namespace spbpm
