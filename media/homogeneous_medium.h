// A medium of constant coefficients, bounded only by the shapes that name it.
#pragma once
#include "media/medium.h"

namespace spbpm {

class HomogeneousMedium final : public Medium {
public:
    HomogeneousMedium(std::string name, MediumCoefficients c, PhaseFunction phase);
    /// sigma_t with albedo, or sigma_a with sigma_s; `scale` multiplies both;
    /// and what it emits, `emission` or `temperature`.
    static std::unique_ptr<Medium> create(const std::string& name, const SceneNode& node);

    MediumCoefficients at(Vec3) const override { return c_; }
    MajorantIterator majorants(Vec3, Vec3, float tMax) const override { return {c_.sigmaT.maxValue(), tMax}; }
    /// exp(-sigma_t tMax), in closed form.
    Rgb transmittance(Vec3, Vec3, float tMax, Rng&) const override;
    void setEmitterBoxes(const std::vector<Bounds3>& boxes) override;

private:
    MediumCoefficients c_;
};

}  // namespace spbpm
