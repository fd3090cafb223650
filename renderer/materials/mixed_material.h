// A material that is a sum of two parts of different kinds, f = f_0 + f_1, of
// which at most one has a density (non-delta lobes) and the other is a delta
// lobe or no surface at all: smooth plastic (a delta reflection over a glossy
// base), mask (a hole and a surface). Each part is scale_k times a material of
// its own, drawn with probability P_k(wo):
//   sample: part k with P_k, then its own lobes; weight scale_k w_k / P_k and
//           density P_k p_k, which is the whole material's, since no other part has one;
//   eval, pdf: the part with a density, scale_k f_k and P_k p_k.
// A backward path picks the part itself (choosePart) wherever it decides whether
// to keep its photon, so that a photon holds a part with a density alone and
// its merges and the path going on from it weigh alike.
#pragma once
#include <array>
#include "materials/material.h"

namespace spbpm {

class MixedMaterial : public Material {
public:
    Kind kind() const override { return Kind::Mixed; }
    bool keepsPhoton() const override;
    /// Its first part, a delta lobe or a hole, passes paths on.
    bool passesPaths() const override { return true; }
    Part choosePart(const SurfaceHit& hit, Vec3 wo, float u) const override;
    Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const override;
    std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u, Transport mode) const override;
    /// The parts' materials, whatever the hit: the first never has a density.
    virtual std::array<const Material*, 2> parts() const = 0;

protected:
    struct WeightedPart {
        const Material* material;
        float probability;  // P_k(wo); the two sum to 1
        float scale;        // f_k = scale f of the material
    };
    using Parts = std::array<WeightedPart, 2>;
    /// The two parts at the hit, seen from wo, in the order of parts().
    virtual Parts partsAt(const SurfaceHit& hit, Vec3 wo) const = 0;
};

/// Whether a material has lobes with a density (non-delta): diffuse, glossy,
/// or a mixed one whose second part has.
bool hasDensity(const Material& material);

}  // namespace spbpm
