// A smooth interface between two dielectrics: Fresnel-weighted specular reflection
// and refraction.
#pragma once
#include "materials/material.h"
#include "textures/texture.h"

namespace spbpm {

/// What a dielectric interface is, for the solid and the thin one alike: its
/// relative index and the colours of its two lobes.
struct DielectricInterface {
    float eta;  // n_inside / n_outside, the inside being behind the front normal
    RgbTexture reflectance, transmittance;

    /// The keys both materials take (their tables list them).
    static DielectricInterface read(const SceneNode& node);
};

class Dielectric final : public Material {
public:
    Dielectric(float interiorIor, float exteriorIor, Rgb reflectance = Rgb(1), Rgb transmittance = Rgb(1))
        : interface_{interiorIor / exteriorIor, reflectance, transmittance} {}
    explicit Dielectric(const DielectricInterface& interface) : interface_(interface) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    /// Reflection with probability F, refraction with 1 - F, so the weight is 1 for
    /// reflection and, for refraction, 1 / eta_rel^2 for radiance and 1 for flux;
    /// each times its lobe's colour (Mitsuba's specular_reflectance and _transmittance).
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u,
                                     Transport mode) const override;

private:
    DielectricInterface interface_;
};

}  // namespace spbpm
