// A rough interface between two dielectrics (Mitsuba's roughdielectric; Walter
// et al. 2007). With eta the index behind wi over the index on wo's side, and
// the half vector m = (wo + eta wi) / |..| turned to the front normal,
//   reflection    f = F D G / (4 |cos_o| |cos_i|)                         (eta = 1)
//   transmission  f = (1 - F) D G |wo . m| |wi . m| / (|cos_o| |cos_i| (wo . m + eta wi . m)^2)
// for radiance (flux carries another eta^2), F the dielectric Fresnel
// reflectance at wo . m; each lobe times its colour.
#pragma once
#include "materials/dielectric.h"
#include "materials/microfacet.h"

namespace spbpm {

class RoughDielectric final : public MicrofacetMaterial {
public:
    RoughDielectric(Roughness roughness, const DielectricInterface& interface)
        : MicrofacetMaterial(std::move(roughness)), interface_(interface) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    /// A normal visible from wo, then reflection about it with probability F,
    /// refraction through it otherwise: weight G1(wi, m) (times 1 / eta^2 for
    /// refracted radiance) and the lobe's colour.
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

private:
    /// The half vector of wo and wi (local, z the front normal), and whether
    /// they form a reflection; empty where no microfacet joins them.
    struct HalfVector {
        Vec3 m;
        bool reflection;
        float eta;  // the index behind wi over wo's
    };
    std::optional<HalfVector> halfVector(const SurfaceHit& hit, Vec3 o, Vec3 i, Vec3 wo, Vec3 wi) const;
    /// The density of wi: the lobe's probability, the visible normal's, the Jacobian.
    static float lobePdf(const MicrofacetDistribution& distribution, Vec3 o, Vec3 i, const HalfVector& h, float fresnel);

    DielectricInterface interface_;
};

}  // namespace spbpm
