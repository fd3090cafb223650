// A thin dielectric sheet (Mitsuba's thindielectric): light reflects with the
// sheet's total reflectance R' = R + T^2 R / (1 - R^2) (T = 1 - R, R the
// interface's Fresnel reflectance: every internal bounce summed) and otherwise
// passes straight through, undeviated; both lobes of weight 1 (times their colours).
#pragma once
#include "materials/dielectric.h"

namespace spbpm {

class ThinDielectric final : public Material {
public:
    ThinDielectric(float interiorIor, float exteriorIor) : interface_{interiorIor / exteriorIor, Rgb(1), Rgb(1)} {}
    explicit ThinDielectric(const DielectricInterface& interface) : interface_(interface) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;
    /// R' at the cosine of incidence.
    float sheetReflectance(float cosTheta) const;

private:
    DielectricInterface interface_;
};

}  // namespace spbpm
