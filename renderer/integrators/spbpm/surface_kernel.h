// The support of a backward photon's kernel on its surface, and its area A, the
// density estimate's normalization:
//   L = f / (N A) sum_j Phi_j   over the forward rays j that land in the support.
// A must be the area of exactly where those rays can land, or every edge of the
// image is biased. The support is the part of the surface that lies
//   - within r of the photon (a ball), in the slab |height| < 0.1 r about its
//     tangent plane, turned less than 30 degrees from its normal (its own surface,
//     not a wall beside it, nor a parallel one just above or below);
//   - on the photon's side of every wall that rises from that surface within r
//     (the walls of a room, a thin partition, the side of a box standing on it).
//     Beyond a wall the surface is either out of the light's reach (outside the
//     room, under the box) or lit by another part of the room (behind the
//     partition); either way it is not part of this photon's neighbourhood.
// Away from edges A = pi r^2; at a straight wall it is the truncated disk; where
// the surface ends (a free edge, a solid's convex edge) it is the part of the disk
// the surface covers. A is computed exactly from the primitives near the photon
// (Embree's point query, which sees triangles only): each of the photon's own
// triangles cut by the slab and the walls, met with the ball; a photon on a
// sphere has the cap within the ball and the slab (pi r^2 while r < 0.2 R, by
// Archimedes), cut by the walls.
// Other spheres neither cut nor add (a sphere resting on the surface shades it
// gradually; it hides no area). A wall is found where it crosses the
// height 0.05 r above the surface, and its trace there is taken as a straight
// line: the support is then a little smaller than it could be near a wall's end,
// which loses deposits but biases nothing, since A is the area of the same set.
#pragma once
#include <array>
#include <cstdint>
#include <vector>
#include "geometry/geometry.h"

namespace spbpm {

/// A surface turned less than 30 degrees from the photon's is its own.
constexpr float kSameSurfaceCos = 0.8660254f;
/// The support's slab: |height| < kSlabHalfThickness r about the tangent plane.
constexpr float kSlabHalfThickness = 0.1f;

/// A wall's trace on the photon's surface: the support keeps dot(x - p, m) < h.
struct KernelEdge {
    Vec3 m;   // unit, in the tangent plane, away from the photon
    float h;  // the wall's distance from the photon, in [0, r)
};

struct SurfaceKernel {
    /// The nearest walls kept; farther ones are left out of the support and its area alike.
    static constexpr int kMaxEdges = 4;
    float area = 0;
    uint32_t edgeCount = 0;
    std::array<KernelEdge, kMaxEdges> edges{};
};

/// The support and area of the kernel of radius sqrt(radius2) at p on `shape`,
/// of normal n there; a full disk (pi r^2, no edges) when clipToEdges is false.
/// nearby is scratch space for the point query.
SurfaceKernel surfaceKernel(const Geometry& geometry, const Shape& shape, Vec3 p, Vec3 n, float radius2,
                            bool clipToEdges, std::vector<NearbyPrimitive>& nearby);

}  // namespace spbpm
