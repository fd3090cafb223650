// Lights with a delta in position: the isotropic point light and the spot light.
#pragma once
#include "core/frame.h"
#include "lights/light.h"

namespace spbpm {

class PointLight final : public Light {
public:
    PointLight(Vec3 position, Rgb intensity) : position_(position), intensity_(intensity) {}
    static std::unique_ptr<Light> create(const SceneNode& node);

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    Vec3 referencePoint() const override { return position_; }

private:
    Vec3 position_;
    Rgb intensity_;  // per steradian
};

/// Mitsuba's spot light: full intensity within beam_width of the axis, falling
/// linearly in angle to zero at cutoff_angle.
class SpotLight final : public Light {
public:
    SpotLight(Vec3 position, Vec3 target, Rgb intensity, float cutoffDegrees, float beamWidthDegrees);
    static std::unique_ptr<Light> create(const SceneNode& node);

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    Vec3 referencePoint() const override { return position_; }
    /// The factor in [0, 1] on the intensity towards world direction w.
    float falloff(Vec3 w) const;

private:
    Vec3 position_;
    Frame frame_;  // n is the axis
    Rgb intensity_;
    float cutoff_, beamWidth_;  // radians
    float cosCutoff_, cosBeamWidth_;
};

}  // namespace spbpm
