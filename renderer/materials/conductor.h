// A smooth conductor: a perfect mirror, or one of complex index eta + i k whose
// Fresnel reflectance falls with the angle; its reflectance multiplies the
// reflected light. On both sides, or on the front only when one-sided.
#pragma once
#include "materials/material.h"

namespace spbpm {

class Conductor final : public Material {
public:
    explicit Conductor(Rgb reflectance, bool oneSided = false) : reflectance_(reflectance), oneSided_(oneSided) {}
    /// A conductor of complex index eta + i k.
    Conductor(Rgb reflectance, Rgb eta, Rgb k, bool oneSided)
        : reflectance_(reflectance), oneSided_(oneSided), fresnel_(true), eta_(eta), k_(k) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Kind kind() const override { return Kind::Specular; }
    Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
    float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float, Vec2, Transport) const override;

private:
    Rgb reflectance_;
    bool oneSided_;
    bool fresnel_ = false;  // false: the perfect mirror
    Rgb eta_, k_;
};

}  // namespace spbpm
