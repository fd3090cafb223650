// The scene's surfaces on Embree 3: one Embree geometry per shape, its ID the
// shape's index. Null-material shapes are invisible to shadow rays.
#pragma once
#include <embree3/rtcore.h>
#include <optional>
#include <vector>
#include "geometry/shape.h"
#include "geometry/surface_hit.h"

namespace spbpm {

/// A guard on the null surfaces one ray may cross: no real scene nests this many.
inline constexpr int kMaxNullCrossings = 1024;

struct Ray {
    Vec3 o, d;  // d need not be unit length: t is measured in units of |d|
    float tMax = INFINITY;
};

/// Writes ray over t in [tNear, ray.tMax] into Embree's form in place: building
/// it elsewhere and copying the struct would load it whole right after its fields
/// were stored one by one, which stalls on store forwarding.
inline void setEmbreeRay(RTCRay& r, const Ray& ray, float tNear = 0) {
    r.org_x = ray.o.x; r.org_y = ray.o.y; r.org_z = ray.o.z;
    r.dir_x = ray.d.x; r.dir_y = ray.d.y; r.dir_z = ray.d.z;
    r.tnear = tNear;
    r.tfar = ray.tMax;
    r.time = 0;
    r.mask = ~0u;
    r.id = 0;
    r.flags = 0;
}

/// A ray crossing a medium boundary: which shape, and whether it enters the
/// shape's interior (travels against its front normal).
struct BoundaryCrossing {
    const Shape* shape = nullptr;
    bool entering = false;
    float t = 0;  // along the ray
};

/// A unit direction off the axes and diagonals, for probe rays that must not run
/// along the walls of an axis-aligned room (point location, kernel probes).
inline const Vec3 kOffAxisDirection = normalize(Vec3(0.5733f, 0.5789f, 0.5797f));

/// Surfaces closer than this many ray offsets (Shape::offsetScale) are one place.
inline constexpr float kCoincidence = 4;

/// Whether a surface of bounds `other` may meet the surface of a medium boundary
/// of bounds `boundary`, to within `window`: their boxes meet, and `other` is not
/// well inside the boundary's box (exact for a box-shaped boundary, the usual
/// one; a sphere or mesh boundary touched from inside its box is missed).
inline bool mayMeetBoundary(const Bounds3& boundary, const Bounds3& other, float window) {
    return boundary.grown(window).overlaps(other) && !boundary.grown(-window).contains(other);
}

/// A primitive of a surface near a point.
struct NearbyPrimitive {
    const Shape* shape;
    uint32_t primitive;  // the triangle of a mesh; 0 for a sphere
};

class Geometry {
public:
    /// shapes must outlive the Geometry and stay where they are.
    explicit Geometry(const std::vector<Shape>& shapes);
    ~Geometry();
    Geometry(const Geometry&) = delete;
    Geometry& operator=(const Geometry&) = delete;

    /// The closest hit. Where a null surface lies on a scattering one (a medium's
    /// boundary laid on a floor or a wall), the scattering surface is the hit:
    /// a ray reaches such a place only from inside the medium, and what it
    /// meets there is the floor; crossing the null surface first would step past
    /// the floor and out of the room.
    std::optional<SurfaceHit> intersect(const Ray& ray) const;
    /// What the closest hit is, without its geometry: enough to bound a free flight,
    /// which in a dense medium usually ends before the surface.
    struct ClosestHit {
        float t;
        const Shape* shape;
        uint32_t primitive;
        float u, v;
    };
    std::optional<ClosestHit> closestHit(const Ray& ray) const;
    /// The full hit of a closestHit result, written into hit.
    void surfaceHit(const Ray& ray, const ClosestHit& closest, SurfaceHit& hit) const;
    /// The first hit on a surface that scatters, passing through null surfaces as
    /// shadow rays do; t is measured from ray.o. Empty when the ray escapes (or
    /// crosses an implausible number of null surfaces). rays counts the casts.
    std::optional<SurfaceHit> intersectSurface(const Ray& ray, uint64_t& rays) const;
    /// The same into `hit`, which is left as it was when the ray escapes.
    bool intersectSurface(const Ray& ray, uint64_t& rays, SurfaceHit& hit) const;
    /// True when anything but a null surface lies on the ray in (0, tMax).
    bool occluded(const Ray& ray) const;

    /// Every medium-boundary surface that ray crosses for t in [t0, t1] (at most
    /// `capacity`, each shape once at its nearest crossing), for where two
    /// boundaries touch and one crossing is two, and to locate a point's medium.
    /// Returns the count written to out.
    int boundaryCrossings(const Ray& ray, float t0, float t1, BoundaryCrossing* out, int capacity) const;

    /// Every triangle of a scattering surface whose bounds come within radius
    /// of p (Embree's point query, which sees triangles alone): a superset of
    /// those that do, written to out. With everySurface, those of null surfaces
    /// too, and every sphere whose box does (a loop over the spheres).
    void primitivesNear(Vec3 p, float radius, std::vector<NearbyPrimitive>& out, bool everySurface = false) const;

    Bounds3 bounds() const { return bounds_; }
    /// The Embree device, for other acceleration structures (the volume photon map).
    RTCDevice device() const { return device_; }

private:
    // The hit's geometry, written into `hit` field by field: returned structs were
    // reloaded whole right after, which stalls on store forwarding.
    void hitOnTriangles(const Shape& shape, uint32_t prim, float u, float v, SurfaceHit& hit) const;
    void hitOnSphere(const Shape& shape, const Ray& ray, float t, SurfaceHit& hit) const;

    struct CrossingQuery;
    static void collectCrossing(const RTCFilterFunctionNArguments* args);
    struct HitQuery;
    static void skipWhenScatterersOnly(const RTCFilterFunctionNArguments* args);
    std::optional<ClosestHit> firstHit(const Ray& ray, float tNear, bool scatterersOnly) const;
    void hitOn(const Shape& shape, const Ray& ray, const RTCHit& rtcHit, float t, SurfaceHit& hit) const;

    const std::vector<Shape>& shapes_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    RTCScene boundaries_ = nullptr;  // the medium boundaries alone; null when there are none
    std::vector<uint32_t> spheres_;  // the shapes that are spheres
    std::vector<bool> nullOnScatterer_;  // per shape: a null surface whose bounds meet a scattering shape's
    Bounds3 bounds_;
};

}  // namespace spbpm
