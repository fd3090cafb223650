// A smooth conductor: a perfect mirror, or one of complex index eta + i k whose
// Fresnel reflectance falls with the angle; its reflectance multiplies the
// reflected light. On both sides, or on the front only when one-sided.
#pragma once
#include "materials/material.h"
#include "textures/texture.h"

namespace spbpm {

/// What a conductor reflects, smooth or rough: its colour times, unless it is the
/// perfect mirror, the Fresnel reflectance of its complex index eta + i k.
struct ConductorReflectance {
    RgbTexture reflectance{Rgb(1)};
    bool fresnel = false;  // false: the perfect mirror
    RgbTexture eta, k;     // each a colour or a texture

    /// The keys both conductors take (their tables list them).
    static ConductorReflectance read(const SceneNode& node);
    /// The reflected fraction at the hit, at the cosine of incidence on the (micro)surface.
    Rgb at(const SurfaceHit& hit, float cosTheta) const;
};

class Conductor final : public Material {
public:
    explicit Conductor(Rgb reflectance, bool oneSided = false) : reflection_{reflectance, false, Rgb(0), Rgb(0)}, oneSided_(oneSided) {}
    /// A conductor of complex index eta + i k.
    Conductor(Rgb reflectance, Rgb eta, Rgb k, bool oneSided) : reflection_{reflectance, true, eta, k}, oneSided_(oneSided) {}
    Conductor(const ConductorReflectance& reflection, bool oneSided) : reflection_(reflection), oneSided_(oneSided) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const override;

private:
    ConductorReflectance reflection_;
    bool oneSided_;
};

}  // namespace spbpm
