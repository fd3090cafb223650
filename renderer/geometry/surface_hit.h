// What a ray learns where it hits a surface.
#pragma once
#include <cmath>
#include <cstdint>
#include "core/frame.h"
#include "core/vector.h"

namespace spbpm {

struct Shape;

/// The step off a surface, relative to the magnitude of the coordinates involved:
/// 2^-18, i.e. 32 float ulps. Embree's and our own hit-point errors are a few ulps,
/// so a ray leaving from p + offset never finds its own surface again, and since the
/// step scales with the coordinates it means the same at every scene scale.
inline constexpr float kRelativeOffset = 0x1p-18f;
inline float magnitude(Vec3 p) { return maxComponent(abs(p)); }

struct SurfaceHit {
    float t = 0;            // ray parameter of the hit
    Vec3 p;                 // position, recomputed from the primitive (not o + t d)
    Vec3 ng;                // geometric normal on the shape's front side
    Vec3 ns;                // shading normal, same hemisphere as ng
    Vec2 uv;                // texture coordinates (see TriangleMesh::uvs and UvMap)
    Vec3 dpdu, dpdv;        // the surface's derivatives along u and v (Mitsuba's dp_du, dp_dv): where
                            // anisotropy points, and what a bump map's slopes bend
    float offsetScale = 0;  // how far to step off the surface to leave it: see offsetOrigin
    const Shape* shape = nullptr;
    uint32_t primitive = 0;

    Frame shadingFrame() const { return Frame(ns); }
    /// The frame of normal n (ns, or -ns seen from the back) whose s follows u, as
    /// Mitsuba's shading frame: s = normalize(dpdu - n (n . dpdu)), t = n x s.
    /// Where dpdu vanishes or lies along n, Frame(n).
    Frame tangentFrame(Vec3 n) const {
        const Vec3 s = dpdu - n * dot(n, dpdu);
        const float len2 = lengthSquared(s);
        if (!(len2 > 1e-12f * lengthSquared(dpdu))) return Frame(n);
        Frame f;
        f.n = n;
        f.s = s / std::sqrt(len2);
        f.t = cross(n, f.s);
        return f;
    }
    /// True when w leaves the surface on its front side.
    bool onFront(Vec3 w) const { return dot(w, ng) > 0; }
};

/// A ray origin that leaves the surface in direction w without finding it again.
/// The step is a fixed number of float ulps of the hit's magnitude, so it means the
/// same at every scene scale (see Geometry for how offsetScale is set).
inline Vec3 offsetOrigin(const SurfaceHit& hit, Vec3 w) {
    return hit.p + faceForward(hit.ng, w) * hit.offsetScale;
}

}  // namespace spbpm
