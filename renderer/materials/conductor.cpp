#include "materials/conductor.h"
#include "core/scene_node.h"

namespace spbpm {

std::unique_ptr<Material> Conductor::create(const SceneNode& node) {
    Rgb rho = node.getRgbIn("reflectance", Rgb(1), 0.0f, 1.0f);
    node.finish();
    return std::make_unique<Conductor>(rho);
}

}  // namespace spbpm
