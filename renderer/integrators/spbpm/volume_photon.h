// A volume backward photon: where a backward path from the camera made its
// first real collision in a medium, with what forward rays need to add their
// in-scattered light to its pixel.
#pragma once
#include <cstdint>
#include "core/rgb.h"
#include "core/vector.h"
#include "integrators/spbpm/beam_kernel.h"
#include "media/phase_function.h"

namespace spbpm {

struct VolumePhoton {
    Vec3 p;
    Vec3 wo;              // back along the backward path, towards the camera
    Rgb beta;             // backward-path throughput, the albedo at p included
    float g = 0;          // the medium's Henyey-Greenstein parameter at p
    PhaseFunction::Split merged{INFINITY, 1, 1};  // the photon merges merged.of(p) (phase_mix.h)
    float radius2 = 0;    // this iteration's squared radius (of the 2D kernel around a beam)
    KernelBoundary boundary;  // the planes within the radius that cut its kernel's support
    float mergeDensity = 0; // spbpm-mis: pi r^2 N in its merges' weights (path_mis.h); 0: they weigh 1
    uint32_t slot = 0;      // position of its pixel in the iteration's list of traced pixels
    uint16_t segments = 0;  // path segments from the camera to here
};

}  // namespace spbpm
