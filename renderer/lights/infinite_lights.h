// Lights at infinity: the directional light and the constant environment. Their
// forward rays start on a disk just outside the scene's bounding sphere.
#pragma once
#include "core/frame.h"
#include "lights/light.h"

namespace spbpm {

class DirectionalLight final : public Light {
public:
    DirectionalLight(Vec3 direction, Rgb irradiance) : direction_(normalize(direction)), irradiance_(irradiance) {}
    static std::unique_ptr<Light> create(const SceneNode& node);

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, float uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, float uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    void setSceneSphere(const SceneSphere& s) override { sphere_ = s; }
    /// Forward rays start outside the scene's bounding sphere.
    Vec3 referencePoint() const override { return sphere_.center + Vec3(2 * sphere_.radius, 0, 0); }

private:
    Vec3 direction_;  // the direction light travels in
    Rgb irradiance_;  // on a surface perpendicular to direction_
    SceneSphere sphere_;
};

class ConstantEnvironment final : public Light {
public:
    explicit ConstantEnvironment(Rgb radiance) : radiance_(radiance) {}
    static std::unique_ptr<Light> create(const SceneNode& node);

    Rgb Le() const { return radiance_; }
    /// Directions are drawn uniformly on the sphere.
    static float pdfLi() { return 1 / (4 * 3.14159265358979323846f); }

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, float uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, float uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;
    void setSceneSphere(const SceneSphere& s) override { sphere_ = s; }
    /// Forward rays start outside the scene's bounding sphere.
    Vec3 referencePoint() const override { return sphere_.center + Vec3(2 * sphere_.radius, 0, 0); }

private:
    Rgb radiance_;
    SceneSphere sphere_;
};

}  // namespace spbpm
