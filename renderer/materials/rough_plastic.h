// A rough plastic (Mitsuba's roughplastic): a diffuse base under a rough
// dielectric coat of relative index eta, as Mitsuba builds it (after Weidlich
// and Wilkie 2007). With T(mu) the coat's transmittance at cosine mu (what its
// rough interface lets through, light lost to masking included) and R_int its
// reflectance, from inside, of the diffuse light the base sends up,
//   f = F(wo . m) D G / (4 cos_o cos_i) specular                      (the coat)
//     + diffuse / (1 - R_int [diffuse, when nonlinear]) T(cos_o) T(cos_i) / (pi eta^2)
// T is tabulated at 64 cosines and interpolated linearly, and R_int is twice
// the mean of R(mu) mu over them, as Mitsuba computes both; each value of the
// tables is an integral over the visible normals by Gauss-Legendre quadrature.
// Reflects on the side wo lies on, or on the front only when one-sided.
#pragma once
#include <array>
#include "materials/microfacet.h"
#include "materials/plastic_layers.h"

namespace spbpm {

class RoughPlastic final : public MicrofacetMaterial {
public:
    using Layers = PlasticLayers;
    static constexpr int kTableSize = 64;

    RoughPlastic(MicrofacetDistribution distribution, const Layers& layers, bool oneSided = false);
    static std::unique_ptr<Material> create(const SceneNode& node);

    /// The diffuse base keeps photons whatever the coat's roughness.
    bool keepsPhoton() const override { return true; }
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

    /// The coat's transmittance at cosine mu, from the table.
    float coatTransmittance(float mu) const;
    float internalReflectance() const { return coat_.internalReflectance; }

private:
    struct CoatTables {
        std::array<float, kTableSize> transmittance;  // T at the cosines k / 63
        float internalReflectance;
    };
    static CoatTables coatTables(const MicrofacetDistribution& distribution, float eta);
    /// The probability of sampling the coat's lobe at cos_o.
    float coatProbability(float cosO) const;
    float pdfLocal(Vec3 o, Vec3 i) const;
    /// f at the hit (whose colours it looks up) in the frame of the side wo lies on.
    Rgb evalLocal(const SurfaceHit& hit, Vec3 o, Vec3 i) const;

    MicrofacetDistribution distribution_;  // Mitsuba's roughplastic is isotropic, its alpha a number
    Layers layers_;
    bool oneSided_;
    CoatTables coat_;
    float specularWeight_;  // PlasticLayers::specularWeight
};

}  // namespace spbpm
