// A smooth plastic (Mitsuba's plastic): a diffuse base under a smooth
// dielectric coat of relative index eta. Its two parts (mixed_material.h),
// each scaled by the Fresnel factor of wo, so that F(cos_o) is computed once:
//   the coat, F(cos_o) times a mirror of reflectance specular;
//   the base, (1 - F(cos_o)) times
//             f = diffuse / (1 - F_dr,int [diffuse, when nonlinear]) (1 - F(cos_i)) / (pi eta^2),
// where F_dr,int = F_dr(1 / eta) is the share of the base's diffuse light the
// coat reflects back down. The coat is drawn with probability
// F s / (F s + (1 - F)(1 - s)), s the specular mean over both means (Mitsuba's
// specular sampling weight), the base otherwise, drawn by cos / pi. Reflects on
// the side wo lies on, or on the front only when one-sided.
#pragma once
#include "materials/mixed_material.h"
#include "materials/plastic_layers.h"

namespace spbpm {

class SmoothPlastic final : public MixedMaterial {
public:
    SmoothPlastic(const PlasticLayers& layers, bool oneSided = false);
    SmoothPlastic(const SmoothPlastic&) = delete;  // its parts refer to it
    SmoothPlastic& operator=(const SmoothPlastic&) = delete;
    static std::unique_ptr<Material> create(const SceneNode& node);

    std::array<const Material*, 2> parts() const override { return {&coat_, &base_}; }

private:
    class Coat final : public Material {
    public:
        explicit Coat(const SmoothPlastic& plastic) : plastic_(plastic) {}
        Kind kind() const override { return Kind::Specular; }
        Rgb eval(const SurfaceHit&, Vec3, Vec3) const override { return Rgb(0); }
        float pdf(const SurfaceHit&, Vec3, Vec3) const override { return 0; }
        std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

    private:
        const SmoothPlastic& plastic_;
    };
    class Base final : public Material {
    public:
        explicit Base(const SmoothPlastic& plastic) : plastic_(plastic) {}
        Kind kind() const override { return Kind::Glossy; }
        bool keepsPhoton() const override { return true; }
        Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
        float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
        std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

    private:
        const SmoothPlastic& plastic_;
    };

    Parts partsAt(const SurfaceHit& hit, Vec3 wo) const override;
    /// cos_o at the shading normal of the side the plastic reflects on; 0 where it does not.
    float cosineOut(const SurfaceHit& hit, Vec3 wo) const;

    PlasticLayers layers_;
    bool oneSided_;
    float internalReflectance_;  // F_dr(1 / eta)
    float specularWeight_;       // PlasticLayers::specularWeight
    Coat coat_{*this};
    Base base_{*this};
};

}  // namespace spbpm
