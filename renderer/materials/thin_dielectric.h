// A thin dielectric sheet (Mitsuba's thindielectric): light reflects with the
// sheet's total reflectance R' = R + T^2 R / (1 - R^2) (T = 1 - R, R the
// interface's Fresnel reflectance: every internal bounce summed) and otherwise
// passes straight through, undeviated; both lobes of weight 1 (times their colours).
#pragma once
#include "materials/material.h"

namespace spbpm {

class ThinDielectric final : public Material {
public:
    ThinDielectric(float interiorIor, float exteriorIor, Rgb reflectance = Rgb(1), Rgb transmittance = Rgb(1))
        : eta_(interiorIor / exteriorIor), reflectance_(reflectance), transmittance_(transmittance) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;
    /// R' at the cosine of incidence.
    float sheetReflectance(float cosTheta) const;

private:
    float eta_;
    Rgb reflectance_, transmittance_;
};

}  // namespace spbpm
