#include "lights/infinite_lights.h"
#include <cmath>
#include "core/warp.h"
#include "core/scene_node.h"

namespace spbpm {

Vec3 originOnDisk(const SceneSphere& s, Vec3 d, Vec2 u) {
    Vec2 disk = sampleUniformDisk(u);
    Frame f(d);
    return s.center + (f.s * disk.x + f.t * disk.y - d) * s.radius;
}

float diskArea(const SceneSphere& s) { return kPi * s.radius * s.radius; }

LightSample towardsInfinity(const Light& light, Vec3 ref, Vec3 wi, Rgb Li, float pdf, bool delta) {
    LightSample ls;
    ls.wi = wi;
    ls.target = ref + wi;
    ls.infinite = true;
    ls.Li = Li;
    ls.pdf = pdf;
    ls.delta = delta;
    ls.density = light.emissionDensity({}, -wi);
    return ls;
}

// Keys of the `directional` light:
// | key        | default  | range    | meaning                                 |
// |------------|----------|----------|-----------------------------------------|
// | direction  | required | not zero | the direction the light travels in      |
// | irradiance | 1        | [0, inf) | a colour, on a surface facing the light |
std::unique_ptr<Light> DirectionalLight::create(const SceneNode& node) {
    Vec3 d = node.getVec3("direction");
    if (lengthSquared(d) == 0) node.failAt("direction", "must not be zero");
    auto light = std::make_unique<DirectionalLight>(d, node.getRgbIn("irradiance", Rgb(1), 0, INFINITY));
    node.finish();
    return light;
}

std::optional<LightSample> DirectionalLight::sampleLi(Vec3 ref, Vec2, Vec2) const {
    return towardsInfinity(*this, ref, -direction_, irradiance_, 1, true);
}

std::optional<EmissionSample> DirectionalLight::sampleEmission(Vec2 uPosition, Vec2, Vec2) const {
    return EmissionSample{originOnDisk(sphere_, direction_, uPosition), direction_, irradiance_ * diskArea(sphere_), {},
                          emissionDensity({}, direction_)};
}

/// Origins uniform on the disk; one direction.
EmissionDensity DirectionalLight::emissionDensity(Vec3, Vec3) const { return {1 / diskArea(sphere_), 1, 1, 0, true}; }

Rgb DirectionalLight::power() const { return irradiance_ * diskArea(sphere_); }

// Keys of the `constant` light:
// | key      | default | range    | meaning                                 |
// |----------|---------|----------|-----------------------------------------|
// | radiance | 1       | [0, inf) | a colour, the same from every direction |
std::unique_ptr<Light> ConstantEnvironment::create(const SceneNode& node) {
    auto light = std::make_unique<ConstantEnvironment>(node.getRgbIn("radiance", Rgb(1), 0, INFINITY));
    node.finish();
    return light;
}

std::optional<LightSample> ConstantEnvironment::sampleLi(Vec3 ref, Vec2 u, Vec2) const {
    return towardsInfinity(*this, ref, sampleUniformSphere(u), radiance_, pdfLi(), false);
}

std::optional<EmissionSample> ConstantEnvironment::sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2) const {
    Vec3 d = sampleUniformSphere(uDirection);
    // Phi = L / (p(w) p(y)) = L 4 pi pi R^2
    return EmissionSample{originOnDisk(sphere_, d, uPosition), d, radiance_ * (diskArea(sphere_) / uniformSpherePdf()), {},
                          emissionDensity({}, d)};
}

/// Directions uniform on the sphere (sampleLi's too), origins uniform on the disk.
EmissionDensity ConstantEnvironment::emissionDensity(Vec3, Vec3) const {
    return {1 / diskArea(sphere_), uniformSpherePdf(), pdfLi(), 1, true};
}

Rgb ConstantEnvironment::power() const { return radiance_ * (diskArea(sphere_) / uniformSpherePdf()); }

}  // namespace spbpm
