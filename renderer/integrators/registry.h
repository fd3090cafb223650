// The integrators' registry: for each IntegratorType (the `integrator:` key's
// names, render_settings.h), how to make one and the bias model of its
// iterations, which the film's error estimate fits. Adding an integrator means
// a name in kIntegratorNames and an entry here.
#pragma once
#include <memory>
#include "film/film_accumulator.h"
#include "integrators/common/integrator.h"
#include "integrators/render_settings.h"

namespace spbpm {

/// The integrator settings.integrator names, on `threads` threads. It holds
/// on to scene and settings: both must outlive it.
std::unique_ptr<Integrator> makeIntegrator(const Scene& scene, const RenderSettings& settings, int threads);

/// An empty film for the scene, whose error estimate models the bias of the
/// iterations of settings.integrator (none for an unbiased one).
FilmAccumulator makeFilm(const Scene& scene, const RenderSettings& settings);

}  // namespace spbpm
