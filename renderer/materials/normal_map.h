// Mitsuba's `normalmap`: the bent normal of a BSDF's frame
// (perturbed_material.h) is a texture's colour c, n = 2 c - 1 in the
// surface's frame (s along u, z the shading normal), so that (0.5, 0.5, 1)
// bends nothing.
#pragma once
#include "materials/perturbed_material.h"
#include "textures/texture.h"

namespace spbpm {

class NormalMap final : public PerturbedMaterial {
public:
    NormalMap(std::unique_ptr<Material> bsdf, RgbTexture normals, Options options)
        : PerturbedMaterial(std::move(bsdf), options), normals_(std::move(normals)) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

private:
    Vec3 perturbation(const SurfaceHit& hit) const override;

    RgbTexture normals_;
};

}  // namespace spbpm
