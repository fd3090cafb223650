#include "lights/point_lights.h"
#include <cmath>
#include "core/warp.h"
#include "core/scene_node.h"

namespace spbpm {
namespace {

/// Shared by the point and the spot light: light from a point, falling with 1/d^2.
std::optional<LightSample> fromPoint(const Light& light, Vec3 position, Vec3 ref, Rgb intensityTowardsRef) {
    Vec3 d = position - ref;
    float dist2 = lengthSquared(d);
    if (dist2 == 0 || intensityTowardsRef.isBlack()) return std::nullopt;
    LightSample ls;
    ls.wi = d / std::sqrt(dist2);
    ls.target = position;
    ls.Li = intensityTowardsRef / dist2;
    ls.pdf = 1;
    ls.delta = true;
    ls.distance2 = dist2;
    ls.density = light.emissionDensity({}, -ls.wi);
    return ls;
}

}  // namespace

// Keys of the `point` light:
// | key       | default  | range    | meaning                 |
// |-----------|----------|----------|-------------------------|
// | position  | required |          | where the light is      |
// | intensity | 1        | [0, inf) | a colour, per steradian |
std::unique_ptr<Light> PointLight::create(const SceneNode& node) {
    auto light = std::make_unique<PointLight>(node.getVec3("position"), node.getRgbIn("intensity", Rgb(1), 0, INFINITY));
    node.finish();
    return light;
}

std::optional<LightSample> PointLight::sampleLi(Vec3 ref, Vec2, Vec2) const {
    return fromPoint(*this, position_, ref, intensity_);
}

std::optional<EmissionSample> PointLight::sampleEmission(Vec2, Vec2 uDirection, Vec2) const {
    return EmissionSample{position_, sampleUniformSphere(uDirection), intensity_ / uniformSpherePdf(), {},
                          emissionDensity({}, {})};
}

EmissionDensity PointLight::emissionDensity(Vec3, Vec3) const { return {1, uniformSpherePdf(), 1, 0, false}; }

Rgb PointLight::power() const { return intensity_ * (4 * kPi); }

SpotLight::SpotLight(Vec3 position, Vec3 target, Rgb intensity, float cutoffDegrees, float beamWidthDegrees)
    : position_(position), frame_(normalize(target - position)), intensity_(intensity),
      cutoff_(cutoffDegrees * kPi / 180), beamWidth_(beamWidthDegrees * kPi / 180),
      cosCutoff_(std::cos(cutoff_)), cosBeamWidth_(std::cos(beamWidth_)) {}

// Keys of the `spot` light:
// | key          | default             | range             | meaning                                    |
// |--------------|---------------------|-------------------|--------------------------------------------|
// | position     | required            |                   | where the light is                         |
// | target       | required            | not position      | a point on the light's axis                |
// | intensity    | 1                   | [0, inf)          | a colour, per steradian, within beam_width |
// | cutoff_angle | 20                  | [0.001, 90]       | degrees from the axis where the light ends |
// | beam_width   | 0.75 x cutoff_angle | [0, cutoff_angle] | degrees from the axis of full intensity    |
std::unique_ptr<Light> SpotLight::create(const SceneNode& node) {
    Vec3 position = node.getVec3("position");
    Vec3 target = node.getVec3("target");
    if (lengthSquared(target - position) == 0) node.failAt("target", "must differ from position");
    Rgb intensity = node.getRgbIn("intensity", Rgb(1), 0, INFINITY);
    auto cutoff = float(node.getNumberIn("cutoff_angle", 20, 1e-3, 90));
    auto beam = float(node.getNumberIn("beam_width", cutoff * 0.75, 0, 90));
    if (beam > cutoff) node.failAt("beam_width", "must not exceed cutoff_angle");
    node.finish();
    return std::make_unique<SpotLight>(position, target, intensity, cutoff, beam);
}

float SpotLight::falloff(Vec3 w) const {
    float cosTheta = dot(w, frame_.n);
    if (cosTheta <= cosCutoff_) return 0;
    if (cosTheta >= cosBeamWidth_) return 1;
    return (cutoff_ - std::acos(cosTheta)) / (cutoff_ - beamWidth_);
}

std::optional<LightSample> SpotLight::sampleLi(Vec3 ref, Vec2, Vec2) const {
    return fromPoint(*this, position_, ref, intensity_ * falloff(normalize(ref - position_)));
}

std::optional<EmissionSample> SpotLight::sampleEmission(Vec2, Vec2 uDirection, Vec2) const {
    Vec3 d = frame_.toWorld(sampleUniformCone(uDirection, cosCutoff_));
    float f = falloff(d);
    if (f == 0) return std::nullopt;
    return EmissionSample{position_, d, intensity_ * (f / uniformConePdf(cosCutoff_)), {}, emissionDensity({}, d)};
}

/// Directions uniform in the cone of the cutoff.
EmissionDensity SpotLight::emissionDensity(Vec3, Vec3 w) const {
    return {1, dot(w, frame_.n) > cosCutoff_ ? uniformConePdf(cosCutoff_) : 0, 1, 0, false};
}

Rgb SpotLight::power() const {
    // The integral of the falloff over the sphere: 2 pi (1 - (sin c - sin b) / (c - b)),
    // written as 2 pi (1 - cos((c + b) / 2) sinc((c - b) / 2)) so that c = b is no
    // special case.
    double half = (double(cutoff_) - beamWidth_) / 2;
    double sinc = half > 0 ? std::sin(half) / half : 1;
    return intensity_ * float(2 * M_PI * (1 - std::cos((double(cutoff_) + beamWidth_) / 2) * sinc));
}

}  // namespace spbpm
