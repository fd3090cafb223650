// A backward photon (a visible point): where a backward path from the camera
// first met a surface that keeps photons (Lambertian or rough), with what
// forward rays need to add their light to its pixel.
#pragma once
#include <cstdint>
#include "core/rgb.h"
#include "geometry/surface_hit.h"
#include "integrators/spbpm/surface_kernel.h"

namespace spbpm {

class Material;

/// What a deposit needs to evaluate the BSDF of a photon on a glossy surface.
struct GlossyPhoton {
    const Material* material = nullptr;  // nullptr: a Lambertian photon, whose f is stored
    Vec3 wo;                             // towards the camera along its backward path
    bool back = false;                   // wo leaves the surface's back: the photon's normals are turned
    Vec2 uv;                             // the surface's texture coordinates there
    Vec3 dpdu, dpdv;                     // and its derivatives, for anisotropic roughness and bump maps

    /// The surface point the BSDF sees, with the surface's own orientation.
    SurfaceHit hit(Vec3 p, Vec3 ng, Vec3 ns) const {
        SurfaceHit h;
        h.p = p;
        h.ng = back ? -ng : ng;
        h.ns = back ? -ns : ns;
        h.uv = uv;
        h.dpdu = dpdu;
        h.dpdv = dpdv;
        return h;
    }
};

struct BackwardPhoton {
    Vec3 p;
    Vec3 ng, ns;          // geometric and shading normals, both on the side the backward path came from
    Rgb beta;             // backward-path throughput: importance / pdf up to here
    Rgb f;                // a Lambertian photon's BSDF value, the same for every direction
                          // of the hemisphere it faces; 1 for a glossy one
    GlossyPhoton glossy;  // a glossy photon's BSDF, evaluated by each deposit
    float radius2 = 0;    // this iteration's squared radius
    SurfaceKernel kernel; // where forward rays count for it, and that support's area (pi r^2 away from edges)
    float mergeDensity = 0; // spbpm-mis: A N in its merges' weights (path_mis.h); 0: they weigh 1
    uint32_t slot = 0;      // position of its pixel in the iteration's list of traced pixels
    uint16_t segments = 0;  // path segments from the camera to here
};

}  // namespace spbpm
