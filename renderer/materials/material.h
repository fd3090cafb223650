// The scattering of a surface (its BSDF). Directions are world-space unit vectors
// pointing away from the surface: wo towards the viewer (or the previous vertex),
// wi towards the light (or the next vertex).
#pragma once
#include <memory>
#include <optional>
#include "core/rgb.h"
#include "core/vector.h"
#include "geometry/surface_hit.h"

namespace spbpm {

class SceneNode;

/// Which quantity a path carries: camera paths carry radiance (adjoint of
/// importance), forward rays from the lights carry flux (importance transport).
/// They differ at refraction, where radiance is scaled by 1/eta^2.
enum class Transport { Radiance, Importance };

struct BsdfSample {
    Vec3 wi;
    Rgb weight;       // f * |cos theta_i| / pdf
    float pdf = 0;    // solid-angle density; for specular lobes the discrete lobe probability
    bool specular = false;
};

class Material {
public:
    /// Diffuse: Lambertian, f the same for every wi in the hemisphere of wo (the
    /// photon map relies on it); Specular: delta lobes only; Null: no surface.
    enum class Kind { Diffuse, Specular, Null };

    virtual ~Material() = default;
    virtual Kind kind() const = 0;
    bool isSpecular() const { return kind() == Kind::Specular; }
    bool isNull() const { return kind() == Kind::Null; }

    /// The BSDF value f(wo, wi) without the cosine; zero for specular lobes.
    virtual Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const = 0;
    /// The solid-angle density with which sample() returns wi; zero for specular lobes.
    virtual float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const = 0;
    /// Draws wi; uLobe picks between lobes (reflection or refraction), u the direction.
    virtual std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u,
                                             Transport mode) const = 0;
};

/// A one-sided surface (Mitsuba's diffuse and conductor, outside a `twosided`)
/// scatters only on the front its winding gives it: seen from the back, it is black.
inline bool seenFromBack(const SurfaceHit& hit, Vec3 wo) { return dot(wo, hit.ng) <= 0; }

using MaterialFactory = std::unique_ptr<Material> (*)(const SceneNode&);
/// The registry of `type:` names: nullptr for an unknown type.
MaterialFactory findMaterialFactory(const std::string& type);

}  // namespace spbpm
