// Direct light at a scattering vertex (surface or medium), the two halves of
// multiple importance sampling (Veach 1997, power heuristic):
//   Ld = f Li T w_light / p_light     (a light sampled, a shadow ray traced)
//      + f Le T w_bsdf  / p_bsdf      (a BSDF or phase direction sampled, its ray traced)
// with f including the cosine on surfaces, and T the transmittance of the media
// on the way (1 without media). The path tracer and the backward pass share these.
#pragma once
#include <optional>
#include "core/random.h"
#include "core/rgb.h"
#include "geometry/surface_hit.h"
#include "integrators/common/scattering_vertex.h"
#include "scene/scene.h"

namespace spbpm {

class BackwardPathMis;

/// The light-sampling half, shadow ray included; rays counts the rays traced.
/// Beyond a photon that merges (mis), the sample's weight counts its merge too.
Rgb sampleDirectLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays,
                      const BackwardPathMis* mis = nullptr);

/// Both halves: the light-sampling half, and one BSDF- or phase-sampled ray
/// whose emission found (through the media, and that of emitting media along
/// it) takes the other MIS weight.
Rgb directLight(const Scene& scene, const ScatteringVertex& v, Vec3 wo, Rng& rng, uint64_t& rays);

/// The BSDF-sampling half at the end of a sampled direction: the emission found
/// there (hit, or the environment when hit is null), weighted against the chance
/// that light sampling would have picked it. bsdfPdf is the density of the
/// direction from `from`; a specular (or camera) predecessor takes the full weight.
/// Beyond a photon that merges (mis), the weight counts the merge too.
Rgb emissionSeen(const Scene& scene, Vec3 from, Vec3 direction, const SurfaceHit* hit, float bsdfPdf,
                 bool predecessorSpecular, const BackwardPathMis* mis = nullptr);

struct EmissionAlongRay;

/// The same weight for the emission of a medium gathered at point x (with
/// coefficients c) of a ray (media_tracing.h), against light sampling x.
float mediumEmissionWeight(const Scene& scene, const Medium& medium, Vec3 x, const MediumCoefficients& c,
                           const EmissionAlongRay& ray);

}  // namespace spbpm
