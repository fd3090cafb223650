// The material registry: `type:` names to constructors.
#include "core/registry.h"
#include "materials/blend_bsdf.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/diffuse.h"
#include "materials/null_material.h"
#include "materials/rough_conductor.h"
#include "materials/rough_dielectric.h"
#include "materials/rough_plastic.h"
#include "materials/thin_dielectric.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `null` material: none.
std::unique_ptr<Material> NullMaterial::create(const SceneNode& node) {
    node.finish();
    return std::make_unique<NullMaterial>();
}

MaterialFactory findMaterialFactory(const std::string& type) {
    static const Registry<MaterialFactory> registry = {
        {"diffuse", &Diffuse::create},
        {"dielectric", &Dielectric::create},
        {"thindielectric", &ThinDielectric::create},
        {"conductor", &Conductor::create},
        {"roughconductor", &RoughConductor::create},
        {"roughdielectric", &RoughDielectric::create},
        {"roughplastic", &RoughPlastic::create},
        {"blendbsdf", &BlendBsdf::create},
        {"null", &NullMaterial::create},
    };
    return findFactory(registry, type);
}

}  // namespace spbpm
