// Mitsuba's `mask`: a surface with holes, its opacity o in [0, 1] a number or
// a texture (its luminance),
//   f = o f_bsdf + (1 - o) delta(wi = -wo),
// two parts (mixed_material.h): the hole, through which light goes on
// unchanged, drawn with probability 1 - o, and the BSDF, drawn with o, each
// then of weight 1. Light sampling at other vertices sees the surface as
// opaque, as Mitsuba's path tracer does: light through the holes comes by the
// paths that pass them.
#pragma once
#include "materials/mixed_material.h"
#include "materials/null_material.h"
#include "textures/texture.h"

namespace spbpm {

class Mask final : public MixedMaterial {
public:
    Mask(std::unique_ptr<Material> bsdf, RgbTexture opacity) : bsdf_(std::move(bsdf)), opacity_(std::move(opacity)) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    std::array<const Material*, 2> parts() const override { return {&hole_, bsdf_.get()}; }

private:
    Parts partsAt(const SurfaceHit& hit, Vec3 wo) const override;

    NullMaterial hole_;
    std::unique_ptr<Material> bsdf_;
    RgbTexture opacity_;
};

}  // namespace spbpm
