// A backward photon (a visible point): where a backward path from the camera
// first met a non-specular surface, with what forward rays need to add their
// light to its pixel.
#pragma once
#include <cstdint>
#include "core/rgb.h"
#include "geometry/surface_hit.h"
#include "integrators/spbpm/surface_kernel.h"

namespace spbpm {

struct BackwardPhoton {
    Vec3 p;
    Vec3 ng, ns;          // geometric and shading normals, both on the side the backward path came from
    Rgb beta;             // backward-path throughput: importance / pdf up to here
    Rgb f;                // the BSDF value: photons sit on Lambertian surfaces only, where
                          // f is the same for every direction in the hemisphere it faces
    float radius2 = 0;    // this iteration's squared radius
    SurfaceKernel kernel; // where forward rays count for it, and that support's area (pi r^2 away from edges)
    float mergeDensity = 0; // spbpm-mis: A N in its merges' weights (path_mis.h); 0: they weigh 1
    uint32_t slot = 0;      // position of its pixel in the iteration's list of traced pixels
    uint16_t segments = 0;  // path segments from the camera to here
};

}  // namespace spbpm
