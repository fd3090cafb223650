// Mitsuba's `blendbsdf`: a mixture of two BSDFs by a weight w in [0, 1], which
// may be a texture,
//   f = (1 - w) f_0 + w f_1,
// sampled by choosing f_1 with probability w (f_0 otherwise). When both have
// densities, the blend's is the mixture's, (1 - w) p_0 + w p_1, so that each
// weight is f |cos| / pdf: both must then reflect without delta lobes (diffuse,
// rough conductors and plastics, blends); a blend of two Lambertian surfaces is
// Lambertian, any other glossy, and it keeps backward photons where both would.
// When one of them has none (a smooth BSDF, or null), the blend is mixed
// (mixed_material.h): a backward path picks one of the two, and the other may
// be anything.
#pragma once
#include "materials/mixed_material.h"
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

/// A blend one of whose BSDFs has no density: its two parts.
class DeltaBlend final : public MixedMaterial {
public:
    /// `delta` has no density; it is the blend's second BSDF when deltaIsSecond.
    DeltaBlend(std::unique_ptr<Material> delta, std::unique_ptr<Material> other, RgbTexture weight, bool deltaIsSecond)
        : delta_(std::move(delta)), other_(std::move(other)), weight_(std::move(weight)), deltaIsSecond_(deltaIsSecond) {}
    std::array<const Material*, 2> parts() const override { return {delta_.get(), other_.get()}; }

private:
    Parts partsAt(const SurfaceHit& hit, Vec3 wo) const override;

    std::unique_ptr<Material> delta_, other_;
    RgbTexture weight_;
    bool deltaIsSecond_;
};

}  // namespace spbpm
