// A rough conductor (Mitsuba's roughconductor; Walter et al. 2007): microfacets
// that are each a smooth conductor,
//   f(wo, wi) = F(wo . m) D(m) G(wo, wi, m) / (4 cos theta_o cos theta_i),  m = (wo + wi) / |wo + wi|,
// with F the conductor's reflectance (conductor.h). Single scattering between
// microfacets only: light that would bounce among them again is lost, so a white
// furnace sees a little less than 1 at grazing angles and high roughness.
#pragma once
#include "materials/conductor.h"
#include "materials/microfacet.h"

namespace spbpm {

class RoughConductor final : public MicrofacetMaterial {
public:
    RoughConductor(Roughness roughness, const ConductorReflectance& reflection, bool oneSided = false)
        : MicrofacetMaterial(std::move(roughness)), reflection_(reflection), oneSided_(oneSided) {}
    static std::unique_ptr<Material> create(const SceneNode& node);

    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    /// A visible normal m, then wi the mirror of wo about it: weight F G1(wi, m).
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;

private:
    /// The shading frame turned towards wo: both directions lie above it when it reflects.
    static Frame frameFacing(const SurfaceHit& hit, Vec3 wo) { return frameAt(hit, faceForward(hit.ns, wo)); }

    ConductorReflectance reflection_;
    bool oneSided_;
};

}  // namespace spbpm
