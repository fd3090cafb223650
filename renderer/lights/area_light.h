// Emission from a shape's surface: radiance Le leaving the front side (or both).
#pragma once
#include "geometry/shape.h"
#include "geometry/surface_hit.h"
#include "lights/light.h"

namespace spbpm {

class AreaLight final : public Light {
public:
    explicit AreaLight(const Shape& shape) : shape_(shape) {}

    /// Radiance leaving the hit towards w (pointing away from the surface).
    Rgb Le(const SurfaceHit& hit, Vec3 w) const { return emits(hit.ng, w) ? shape_.emission : Rgb(0); }
    /// The solid-angle density with which sampleLi picks the point `onLight` from ref.
    float pdfLi(Vec3 ref, const SurfaceHit& onLight) const;

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, float uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, float uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    Vec3 referencePoint() const override;

private:
    bool emits(Vec3 n, Vec3 w) const { return shape_.twoSided ? dot(n, w) != 0 : dot(n, w) > 0; }

    const Shape& shape_;
};

}  // namespace spbpm
