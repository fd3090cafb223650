// Lambertian reflection: f = rho / pi on whichever side wo lies, or on the
// front only when one-sided.
#pragma once
#include "materials/material.h"
#include "textures/texture.h"

namespace spbpm {

class Diffuse final : public Material {
public:
    explicit Diffuse(RgbTexture reflectance, bool oneSided = false) : reflectance_(std::move(reflectance)), oneSided_(oneSided) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Diffuse; }
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u,
                                     Transport mode) const override;

private:
    RgbTexture reflectance_;
    bool oneSided_;
};

}  // namespace spbpm
