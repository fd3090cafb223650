// A medium that emits (media/volume_emission.h), as a light: its points are
// drawn by the medium's EmitterSampler, with density p(x) per unit volume.
//
// Light sampling at a reference point y picks x and gives, for the usual
// estimate f T Li / pdf, the pair
//   Li = sigma_a Le(x) / sigma(x),   pdf = p(x) |x - y|^2 / sigma(x),
// sigma(x) the largest channel of sigma_t there. Their ratio is the volume
// integral's estimate f T sigma_a Le / (p |x - y|^2), and pdf is the density
// that a path's direction sampling must match for MIS: a path leaving y with
// direction density p(w) gathers x's emission at its tentative collisions
// (media/tracking.h), which as a density per unit volume is taken as
// p(w) sigma(x) / |x - y|^2; both techniques' weights use these same two
// numbers, so they sum to 1 at every point. (sigma stands in for the density of
// the collisions; any positive function where the medium emits keeps the sum.)
//
// Forward rays leave x uniformly over the sphere of directions, with flux
// sigma_a Le(x) 4 pi / p(x). Points outside the shapes the medium fills are
// drawn too and emit nothing (Scene::emissionMedium tells them).
#pragma once
#include "lights/light.h"
#include "media/medium.h"

namespace spbpm {

class MediumLight final : public Light {
public:
    explicit MediumLight(const Medium& medium);

    /// The densities of the techniques at an emitting point x with coefficients c.
    EmissionDensity densityAt(Vec3 x, const MediumCoefficients& c) const;
    /// Light sampling's density of a point with densities `at` (densityAt) from a
    /// point at squared distance d2, as sampleLi gives it.
    static float pdfLi(const EmissionDensity& at, float d2) { return at.cosine > 0 ? at.lightSampling * d2 / at.cosine : 0.0f; }

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    /// (No point of a medium has a normal: densityAt gives its densities.)
    EmissionDensity emissionDensity(Vec3, Vec3) const override { return {}; }
    Rgb power() const override { return power_; }
    Vec3 referencePoint() const override { return reference_; }
    const Medium* emittingMedium() const override { return &medium_; }

private:
    const Medium& medium_;
    Rgb power_;       // estimated from kPowerSamples drawn points
    Vec3 reference_;  // a point it draws
};

}  // namespace spbpm
