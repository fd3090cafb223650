// The kernel of a volume photon is a disk of radius r across each forward ray
// (beam) that passes it (volume_photon_map.h). Near a surface that beams cannot
// cross (a wall, an object, or a medium's boundary with vacuum beyond) part of
// that disk lies where no beam can be, and dividing by pi r^2 would darken the
// medium within r of every boundary (a ball of fog under a uniform sky: 2 % dark
// at its centre, 5 % at its rim). So the kernel's support is the disk cut by
// planes, one for each surface primitive within r, such that all of the
// primitive within r lies beyond it:
//   - a triangle, or a sphere seen from outside: the plane that touches it at
//     its point nearest the photon (its own plane where the photon's foot falls
//     on it), at distance delta, the photon's distance to it;
//   - a sphere of radius R seen from inside, its centre at distance D: the plane
//     across the radius through the photon, at height
//     h = (R^2 - D^2 - r^2) / (2 D), below which the sphere comes no nearer
//     than r (taken as 0 where it is negative, within about r^2 / 2R of the
//     sphere: the one place the support may hold a sliver beyond it).
// A point of the disk on the photon's side of every plane is one the photon
// sees through no surface: a surface between them would come within r, and lie
// beyond its own plane. A primitive that lies wholly beyond a plane already kept
// (the second triangle of a face) adds none.
// The support is then made symmetric about the photon: each plane at delta
// also cuts at -delta (at -max(delta, r / 10): a photon on the surface keeps a
// strip). Forward rays that have scattered deposit light whose density is not
// uniform near a boundary (it grows inwards from a ball's surface), and a
// support on one side of the photon would average it over points deeper in
// than the photon: a bias of first order in r (a ball of fog under a sky was
// 2 % bright at its rim). A support symmetric about the photon has its centroid
// there, and that term vanishes as for the whole disk.
// A beam deposits only where its point nearest the photon lies in the support,
// divided by the support's fraction of the disk; the estimate is then the mean
// of the beams' density over the support, exact wherever that density is
// uniform, and otherwise biased at second order in r, as the whole disk is:
//   a plane cuts the disk in chords at distances c = delta / sqrt(1 - (n.w)^2)
//   (and c' for -max(delta, r / 10)) from its centre, and the part beyond each
//   is the circular segment r^2 (acos(c/r) - (c/r) sqrt(1 - (c/r)^2));
//   several (an edge or a corner of a block of fog) cut a polygon around the
//   disk, met with it exactly (convex_polygon.h).
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>
#include "core/vector.h"

namespace spbpm {

class Scene;
class Medium;
struct NearbyPrimitive;

/// A plane of a kernel's support, which keeps the points x with
/// dot(x - p, n) < distance (n unit, away from the photon at p).
struct KernelPlane {
    Vec3 n;
    float distance = INFINITY;
};

/// The planes that cut a volume photon's kernel, nearest first. Where more than
/// kMaxPlanes distinct ones come within r (a finely tessellated surface seen
/// from inside), the farthest are left out.
struct KernelBoundary {
    static constexpr int kMaxPlanes = 4;
    std::array<KernelPlane, kMaxPlanes> planes{};
    uint32_t count = 0;
};

/// The planes at p, in medium, within r. nearby is scratch space for the point query.
KernelBoundary kernelBoundary(const Scene& scene, Vec3 p, const Medium* medium, float r,
                              std::vector<NearbyPrimitive>& nearby);

/// The support's strip about the photon across a plane, in radii: a photon
/// nearer the surface than this keeps the strip from -kMinHalfWidth r.
constexpr float kMinHalfWidth = 0.1f;

/// Whether a point at `offset` from the photon lies in its support, of squared radius radius2.
inline bool inKernelSupport(const KernelBoundary& boundary, float radius2, Vec3 offset) {
    if (boundary.count == 0) return true;
    const float floor = kMinHalfWidth * std::sqrt(radius2);
    for (uint32_t i = 0; i < boundary.count; ++i) {
        const float height = dot(offset, boundary.planes[i].n), distance = boundary.planes[i].distance;
        if (!(height < distance && -height < std::max(distance, floor))) return false;
    }
    return true;
}

/// The fraction of the disk of squared radius radius2 across direction w,
/// centred on the photon, that lies in its support: in (0, 1], 1 for no plane
/// (then at no cost: it is called per deposit).
float kernelInsideFraction(const KernelBoundary& boundary, float radius2, Vec3 w);

}  // namespace spbpm
