// Lights at infinity: the directional light and the environments (constant, or
// an image: environment_map.h). Their forward rays start on a disk just outside
// the scene's bounding sphere.
#pragma once
#include "core/frame.h"
#include "lights/light.h"

namespace spbpm {

/// A forward ray travelling along d from a disk of the scene sphere's radius, just
/// outside the sphere, perpendicular to d: p(y_0) = 1 / (pi R^2).
Vec3 originOnDisk(const SceneSphere& s, Vec3 d, Vec2 u);
float diskArea(const SceneSphere& s);
/// Light from direction wi at infinity, as sampleLi returns it.
LightSample towardsInfinity(const Light& light, Vec3 ref, Vec3 wi, Rgb Li, float pdf, bool delta);

/// A light at infinity: it learns the scene's bounding sphere, and its forward
/// rays start outside it.
class LightAtInfinity : public Light {
public:
    void setSceneSphere(const SceneSphere& s) final { sphere_ = s; }
    Vec3 referencePoint() const final { return sphere_.center + Vec3(2 * sphere_.radius, 0, 0); }

protected:
    SceneSphere sphere_;
};

/// Light arriving from every direction: what a ray that leaves the scene sees.
class EnvironmentLight : public LightAtInfinity {
public:
    /// The radiance seen looking along the unit direction d.
    virtual Rgb Le(Vec3 d) const = 0;
    /// sampleLi's density of the direction d (solid angle).
    virtual float pdfDirection(Vec3 d) const = 0;
};

class DirectionalLight final : public LightAtInfinity {
public:
    DirectionalLight(Vec3 direction, Rgb irradiance) : direction_(normalize(direction)), irradiance_(irradiance) {}
    static std::unique_ptr<Light> create(const SceneNode& node);

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;

private:
    Vec3 direction_;  // the direction light travels in
    Rgb irradiance_;  // on a surface perpendicular to direction_
};

class ConstantEnvironment final : public EnvironmentLight {
public:
    explicit ConstantEnvironment(Rgb radiance) : radiance_(radiance) {}
    static std::unique_ptr<Light> create(const SceneNode& node);

    Rgb Le(Vec3) const override { return radiance_; }
    float pdfDirection(Vec3) const override { return pdfLi(); }
    /// Directions are drawn uniformly on the sphere.
    static float pdfLi() { return 1 / (4 * 3.14159265358979323846f); }

    std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const override;
    std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const override;
    EmissionDensity emissionDensity(Vec3 n, Vec3 w) const override;
    Rgb power() const override;

private:
    Rgb radiance_;
};

}  // namespace spbpm
