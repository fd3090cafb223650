// The material registry: `type:` names to constructors.
#include "core/registry.h"
#include "materials/blend_bsdf.h"
#include "materials/bump_map.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/diffuse.h"
#include "materials/mask.h"
#include "materials/normal_map.h"
#include "materials/null_material.h"
#include "materials/principled.h"
#include "materials/rough_conductor.h"
#include "materials/rough_dielectric.h"
#include "materials/rough_plastic.h"
#include "materials/smooth_plastic.h"
#include "materials/thin_dielectric.h"
#include "core/scene_node.h"

namespace spbpm {

// Keys of the `null` material: none.
std::unique_ptr<Material> NullMaterial::create(const SceneNode& node) {
    node.finish();
    return std::make_unique<NullMaterial>();
}

std::unique_ptr<Material> createMaterial(const SceneNode& node) {
    static const Registry<MaterialFactory> registry = {
        {"diffuse", &Diffuse::create},
        {"dielectric", &Dielectric::create},
        {"thindielectric", &ThinDielectric::create},
        {"conductor", &Conductor::create},
        {"roughconductor", &RoughConductor::create},
        {"roughdielectric", &RoughDielectric::create},
        {"plastic", &SmoothPlastic::create},
        {"roughplastic", &RoughPlastic::create},
        {"blendbsdf", &BlendBsdf::create},
        {"mask", &Mask::create},
        {"normalmap", &NormalMap::create},
        {"bumpmap", &BumpMap::create},
        {"principled", &Principled::create},
        {"null", &NullMaterial::create},
    };
    // YAML reads a bare `null` as no value, which here can only mean the null material.
    const SceneNode typeNode = node.child("type");
    const std::string type = typeNode.isNull() ? "null" : typeNode.asString();
    const MaterialFactory create = findFactory(registry, type);
    if (!create) {
        std::string names;
        for (const auto& entry : registry) names += (names.empty() ? "" : ", ") + entry.first;
        node.failAt("type", "unknown material type '" + type + "' (" + names + ")");
    }
    return create(node);
}

}  // namespace spbpm
