#include "materials/conductor.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `conductor` material:
// | key         | default | range       | meaning                                      |
// |-------------|---------|-------------|----------------------------------------------|
// | reflectance | 1       | [0, 1]      | a colour multiplying the reflected light     |
// | one_sided   | false   | true, false | extension: black from the back (as Mitsuba's) |
std::unique_ptr<Material> Conductor::create(const SceneNode& node) {
    Rgb rho = node.getRgbIn("reflectance", Rgb(1), 0.0f, 1.0f);
    const bool oneSided = node.getBool("one_sided", false);
    node.finish();
    return std::make_unique<Conductor>(rho, oneSided);
}

}  // namespace spbpm
