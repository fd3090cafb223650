// The kernel of a volume photon is a disk of radius r across each forward ray
// (beam) that passes it (volume_photon_map.h). Near a surface that beams cannot
// cross (a wall, or a medium's boundary with vacuum beyond) part of that disk
// lies where no beam can be, and dividing by pi r^2 would darken the medium
// within r of every boundary (a ball of fog under a uniform sky: 2 % dark at
// its centre, 5 % at its rim). So each volume photon keeps the nearest such
// plane within r, found by six probe rays along the axes of a frame, and a
// beam of direction w deposits divided by the part of its disk on the
// photon's side of the plane:
//   the plane cuts the disk in a chord at distance c = delta / sqrt(1 - (n.w)^2)
//   from its centre (delta: the photon's distance to the plane), and the part
//   beyond the chord is the circular segment r^2 (acos(c/r) - (c/r) sqrt(1 - (c/r)^2)).
#pragma once
#include <cmath>
#include <cstdint>
#include "core/vector.h"

namespace spbpm {

class Scene;
class Medium;

/// The nearest plane within the kernel's radius beyond which no beam passes:
/// its normal, pointing away from the photon, and the photon's distance to it
/// (infinite: none within the radius).
struct KernelBoundary {
    Vec3 n;
    float distance = INFINITY;
};

/// The nearest plane at p, in medium, within r; rays counts the probes.
KernelBoundary kernelBoundary(const Scene& scene, Vec3 p, const Medium* medium, float r, uint64_t& rays);

/// The fraction of the disk of squared radius radius2 across direction w,
/// centred on the photon, that lies on its side of the boundary: in (0, 1], 1
/// for none (then at the cost of one comparison: it is called per deposit).
float kernelInsideFraction(const KernelBoundary& boundary, float radius2, Vec3 w);

}  // namespace spbpm
