// Direct light at a non-specular surface vertex, the two halves of multiple
// importance sampling (Veach 1997, power heuristic):
//   Ld = f Li |cos| w_light / p_light      (a light sampled, a shadow ray traced)
//      + f Le |cos| w_bsdf  / p_bsdf       (a BSDF direction sampled, its ray traced)
// The path tracer and the backward pass share these two functions.
#pragma once
#include <optional>
#include "core/random.h"
#include "core/rgb.h"
#include "geometry/surface_hit.h"
#include "scene/scene.h"

namespace spbpm {

/// The light-sampling half: f Li |cos| w_light / p_light, shadow ray included.
/// shadowRays counts the rays traced.
Rgb sampleDirectLight(const Scene& scene, const SurfaceHit& hit, Vec3 wo, Rng& rng, uint64_t& shadowRays);

/// The BSDF-sampling half at the end of a sampled direction: the emission found
/// there (hit, or the environment when hit is empty), weighted against the chance
/// that light sampling would have picked it. bsdfPdf is the density of the
/// direction from `from`; a specular (or camera) predecessor takes the full weight.
Rgb emissionSeen(const Scene& scene, Vec3 from, Vec3 direction, const std::optional<SurfaceHit>& hit,
                 float bsdfPdf, bool predecessorSpecular);

}  // namespace spbpm
