// Emission from a shape's surface: radiance Le leaving the front side (or both),
// a colour or a texture over the shape's texture coordinates. Points are drawn
// uniformly by area, as Mitsuba's area emitter draws them.
#pragma once
#include "geometry/shape.h"
#include "geometry/surface_hit.h"
#include "lights/light.h"
#include "textures/texture.h"

namespace spbpm {

class AreaLight final : public Light {
public:
    explicit AreaLight(const Shape& shape)
        : shape_(shape), radiance_(shape.emissionTexture ? RgbTexture(shape.emissionTexture) : RgbTexture(shape.emission)) {}

    /// Radiance leaving the hit towards w (pointing away from the surface).
    Rgb Le(const SurfaceHit& hit, Vec3 w) const { return emits(hit.ng, w) ? radiance_.eval(hit) : Rgb(0); }
    /// The solid-angle density with which sampleLi picks the point `onLight` from ref.
    float pdfLi(Vec3 ref, const SurfaceHit& onLight) const;

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    Vec3 referencePoint() const override;

private:
    bool emits(Vec3 n, Vec3 w) const { return shape_.twoSided ? dot(n, w) != 0 : dot(n, w) > 0; }

    const Shape& shape_;
    RgbTexture radiance_;  // over the shape's texture coordinates
};

}  // namespace spbpm
