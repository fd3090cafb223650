// A source of light. Two queries serve the two halves of the method: sampleLi for
// direct light at a backward-path vertex, sampleEmission for forward rays.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include "core/rgb.h"
#include "core/vector.h"

namespace spbpm {

class SceneNode;
class Medium;

/// How densely a light's forward rays and its light sampling reach a point of
/// it (or a direction, at infinity) that emits along w, for the weights of the
/// techniques that sample the same path (integrators/common/path_mis.h).
struct EmissionDensity {
    float position = 1;       // of a forward ray's origin: per unit area (area lights; lights at infinity: on their disk); 1 for a delta
    float direction = 1;      // of its direction w, per unit solid angle; 1 for a delta
    float lightSampling = 1;  // sampleLi's density of the same point per unit area (the environment's: of the direction); 1 for a delta
    float cosine = 0;         // a camera path hitting it: |cos| at the light (area), 1 (environment), 0 (delta lights: never hit)
    bool atInfinity = false;  // the directional light and the environment
};

/// Incident light at a reference point from one sampled point (or direction) of a light.
struct LightSample {
    Vec3 wi;             // unit direction from the reference point towards the light
    Vec3 target;         // shadow-ray end, already stepped off the light's surface
    bool infinite = false;  // target is a direction at infinity: test wi unbounded
    Rgb Li;              // incident radiance (or intensity / d^2 for a point light)
    float pdf = 0;       // solid-angle density of wi; 1 for delta lights
    bool delta = false;
    float distance2 = 0;     // from the reference point to the sampled point (finite lights)
    EmissionDensity density;  // of forward rays leaving the sampled point towards ref
};

/// A forward ray leaving a light, with the flux it carries:
/// Phi_0 = Le |cos theta_0| / (p(y_0) p(w_0)), the light's selection not included.
struct EmissionSample {
    Vec3 o, d;
    Rgb flux;
    /// The medium the ray starts in, where the sample decides it: an emitter that
    /// is a medium boundary emits into the medium of the side the ray leaves
    /// from. Otherwise (none) the ray starts in the light's `medium`.
    std::optional<const Medium*> medium;
    EmissionDensity density = {};
};

/// The sphere that bounds the scene, for lights at infinity.
struct SceneSphere {
    Vec3 center;
    float radius = 1;
};

/// uPrimitive: .x chooses the light's part (a mesh's triangle, a grid's brick),
/// .y is a point's third coordinate where it lies in a volume (an emitting medium).
class Light {
public:
    virtual ~Light() = default;
    virtual std::optional<LightSample> sampleLi(Vec3 ref, Vec2 u, Vec2 uPrimitive) const = 0;
    virtual std::optional<EmissionSample> sampleEmission(Vec2 uPosition, Vec2 uDirection, Vec2 uPrimitive) const = 0;
    /// The densities of forward rays and light sampling for the point (area
    /// lights: with normal n facing w) or direction that emits along w.
    virtual EmissionDensity emissionDensity(Vec3 n, Vec3 w) const = 0;
    /// Total emitted flux, for choosing lights in proportion to power.
    virtual Rgb power() const = 0;
    /// Lights at infinity learn the scene's extent once the geometry is known.
    virtual void setSceneSphere(const SceneSphere&) {}
    /// A point from which this light's forward rays leave (for area lights, just
    /// in front of the surface), to find the medium they start in.
    virtual Vec3 referencePoint() const = 0;
    /// The medium whose emission this light is (lights/medium_light.h), or nullptr.
    virtual const Medium* emittingMedium() const { return nullptr; }

    /// The medium forward rays start in, found from referencePoint once the scene is built.
    const Medium* medium = nullptr;
    /// Set when the light's surface meets a medium boundary (fog lying on an
    /// emitting floor), so that the medium differs from one sample to the next:
    /// each forward ray then locates its own (Scene::emissionMedium).
    bool mediumVaries = false;
};

using LightFactory = std::unique_ptr<Light> (*)(const SceneNode&);
/// The registry of `lights:` types (area lights come from shapes' emission instead).
LightFactory findLightFactory(const std::string& type);

}  // namespace spbpm
