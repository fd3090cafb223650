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
    /// Diffuse: Lambertian, f the same for every wi in the hemisphere of wo;
    /// Glossy: any other f without delta lobes (microfacets); Specular: delta
    /// lobes only; Null: no surface; Mixed: a sum of parts of those kinds
    /// (mixed_material.h), one of which a backward path picks at each vertex.
    enum class Kind { Diffuse, Glossy, Specular, Null, Mixed };

    virtual ~Material() = default;
    virtual Kind kind() const = 0;
    bool isSpecular() const { return kind() == Kind::Specular; }
    bool isNull() const { return kind() == Kind::Null; }
    /// Whether a backward path ends on this surface in a backward photon, whose
    /// forward rays' deposits evaluate f; otherwise it goes on through it as
    /// through a specular chain. Lambertian and rough surfaces keep the photon;
    /// specular and near-specular ones (roughness below kPhotonRoughness, whose
    /// lobes a kernel would blur) pass the path on. The light that reaches a
    /// photon through passing surfaces is a caustic.
    virtual bool keepsPhoton() const { return kind() == Kind::Diffuse; }
    /// Whether some backward paths go on through it (by a delta lobe, a
    /// near-specular one or a mask's hole) instead of keeping their photon:
    /// light that reaches photons that way is a caustic.
    virtual bool passesPaths() const { return !keepsPhoton() && kind() != Kind::Null; }

    /// The material a backward path scatters by here, and the factor its
    /// throughput takes: a mixed material's part k, drawn by u with probability
    /// P_k(wo), weighs |part k| / P_k; any other material is its own only part, of weight 1.
    struct Part {
        const Material* material;
        float weight;
    };
    virtual Part choosePart(const SurfaceHit&, Vec3, float) const { return {this, 1}; }

    /// The BSDF value f(wo, wi) without the cosine; zero for specular lobes.
    virtual Rgb eval(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const = 0;
    /// The solid-angle density with which sample() returns wi; zero for specular lobes.
    virtual float pdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const = 0;
    /// The density with which sample(hit, wo, ..., Transport::Importance) returns
    /// wi: pdf() where the sampling does not depend on the transport (a normal
    /// map's does: its frame follows the view, which importance transport draws).
    virtual float importancePdf(const SurfaceHit& hit, Vec3 wo, Vec3 wi) const { return pdf(hit, wo, wi); }
    /// Draws wi; uLobe picks between lobes (reflection or refraction), u the direction.
    virtual std::optional<BsdfSample> sample(const SurfaceHit& hit, Vec3 wo, float uLobe, Vec2 u,
                                             Transport mode) const = 0;
};

/// The roughness (alpha) from which a glossy surface keeps backward photons.
/// Below it a kernel's estimate of f(wo, wi) for every arriving direction has too
/// much variance (f peaks near 1 / (pi alpha^2)): a transmissive one of 0.1 gave
/// single iterations 20 times the image's mean, one of 0.25 five times (the
/// Cornell box of frosted glass, tests/render_check.h), against 2.5 for diffuse.
inline constexpr float kPhotonRoughness = 0.3f;

/// Reflection needs wo and wi on the same side of the geometric surface (no light
/// through a wall), and on the same side of the shading normal (no negative cosine).
inline bool sameSide(const SurfaceHit& hit, Vec3 wo, Vec3 wi) {
    return dot(wo, hit.ng) * dot(wi, hit.ng) > 0 && dot(wo, hit.ns) * dot(wi, hit.ns) > 0;
}

/// A one-sided surface (Mitsuba's diffuse and conductor, outside a `twosided`)
/// scatters only on the front its winding gives it: seen from the back, it is black.
inline bool seenFromBack(const SurfaceHit& hit, Vec3 wo) { return dot(wo, hit.ng) <= 0; }

/// Whether a reflecting surface, one-sided or not, joins wo and wi.
inline bool reflectsBetween(const SurfaceHit& hit, Vec3 wo, Vec3 wi, bool oneSided) {
    return sameSide(hit, wo, wi) && !(oneSided && seenFromBack(hit, wo));
}

using MaterialFactory = std::unique_ptr<Material> (*)(const SceneNode&);
/// A material built by the registry's constructor for its `type:`; an unknown
/// type is an error naming the known ones.
std::unique_ptr<Material> createMaterial(const SceneNode& node);

}  // namespace spbpm
