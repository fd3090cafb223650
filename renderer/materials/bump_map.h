// Mitsuba's `bumpmap`: the bent normal of a BSDF's frame (perturbed_material.h)
// is that of the surface displaced along its shading normal ns by a height
// field h (a texture's luminance, times scale), its slopes ignoring how ns
// itself turns:
//   dp/du' = dp/du + ns (dh/du - ns . dp/du),  dp/dv' likewise,
//   n = dp/du' x dp/dv', turned to the geometric normal's side.
// A constant offset of h bends nothing; only its slopes do.
#pragma once
#include "materials/perturbed_material.h"
#include "textures/texture.h"

namespace spbpm {

class BumpMap final : public PerturbedMaterial {
public:
    BumpMap(std::unique_ptr<Material> bsdf, RgbTexture height, float scale, Options options)
        : PerturbedMaterial(std::move(bsdf), options), height_(std::move(height)), scale_(scale) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

private:
    Vec3 perturbation(const SurfaceHit& hit) const override;

    RgbTexture height_;
    float scale_;
};

}  // namespace spbpm
