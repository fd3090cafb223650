// Mitsuba's `blendbsdf`: a mixture of two BSDFs by a weight w in [0, 1], which
// may be a texture,
//   f = (1 - w) f_0 + w f_1,
// sampled by choosing f_1 with probability w (f_0 otherwise), its density the
// mixture's, (1 - w) p_0 + w p_1, so that each weight is f |cos| / pdf. Both
// must reflect and be free of delta lobes (diffuse, rough conductors and
// plastics, blends): a blend of two Lambertian surfaces is Lambertian, any other
// is glossy; it keeps backward photons where both would.
#pragma once
#include "materials/material.h"
#include "textures/texture.h"

namespace spbpm {

class BlendBsdf final : public Material {
public:
    BlendBsdf(std::unique_ptr<Material> first, std::unique_ptr<Material> second, RgbTexture weight);
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return kind_; }
    bool keepsPhoton() const override { return bsdfs_[0]->keepsPhoton() && bsdfs_[1]->keepsPhoton(); }
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

private:
    /// w at the hit: the weight's luminance (Mitsuba's eval_1), clamped to [0, 1].
    float weightAt(const SurfaceHit& hit) const;

    std::unique_ptr<Material> bsdfs_[2];
    RgbTexture weight_;
    Kind kind_;
};

}  // namespace spbpm
