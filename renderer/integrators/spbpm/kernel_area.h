// The area of a backward photon's surface within its radius: the kernel's
// normalization. Away from edges it is pi r^2; where a wall cuts the disk (a
// concave edge), a solid's side does (a convex edge) or an open sheet just ends
// (a free edge), forward rays can only land on the part that is there, and
// dividing by pi r^2 would darken every edge of the image. Probe rays along the tangent plane find the distance
// d(theta) to the end of the disk, and
//   A = 1/2 integral_0^{2 pi} min(r, d(theta))^2 dtheta
// is estimated from `directions` equally spaced directions at a random rotation.
#pragma once
#include "core/random.h"
#include "geometry/geometry.h"
#include "integrators/spbpm/backward_photon.h"

namespace spbpm {

/// pi r^2 when directions is 0; rays counts the probe rays cast.
float kernelArea(const Geometry& geometry, const BackwardPhoton& photon, int directions, Rng& rng, uint64_t& rays);

}  // namespace spbpm
