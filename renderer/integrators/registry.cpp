#include "integrators/registry.h"
#include "integrators/path/path_tracer.h"
#include "integrators/spbpm/spbpm_integrator.h"

namespace spbpm {
namespace {

struct IntegratorEntry {
    std::unique_ptr<Integrator> (*create)(const Scene& scene, const RenderSettings& settings, int threads);
    /// w_i of the film's bias model; empty for an unbiased integrator.
    FilmAccumulator::BiasWeight (*biasWeight)(const RenderSettings& settings);
};

const IntegratorEntry& entryOf(IntegratorType type) {
    static const IntegratorEntry spbpm{
        [](const Scene& scene, const RenderSettings& s, int threads) -> std::unique_ptr<Integrator> {
            return std::make_unique<SpbpmIntegrator>(scene, s, s.spbpm, threads, false);
        },
        [](const RenderSettings& s) { return SpbpmIntegrator::biasWeight(s.spbpm); }};
    static const IntegratorEntry spbpmMis{
        [](const Scene& scene, const RenderSettings& s, int threads) -> std::unique_ptr<Integrator> {
            return std::make_unique<SpbpmIntegrator>(scene, s, s.spbpm, threads, true);
        },
        [](const RenderSettings& s) { return SpbpmIntegrator::biasWeight(s.spbpm); }};
    static const IntegratorEntry pathTracer{
        [](const Scene& scene, const RenderSettings& s, int threads) -> std::unique_ptr<Integrator> {
            return std::make_unique<PathTracer>(scene, s, threads);
        },
        [](const RenderSettings&) { return FilmAccumulator::BiasWeight{}; }};
    switch (type) {
        case IntegratorType::Spbpm: return spbpm;
        case IntegratorType::SpbpmMis: return spbpmMis;
        case IntegratorType::PathTracer: return pathTracer;
    }
    return spbpm;
}

}  // namespace

std::unique_ptr<Integrator> makeIntegrator(const Scene& scene, const RenderSettings& settings, int threads) {
    return entryOf(settings.integrator).create(scene, settings, threads);
}

FilmAccumulator makeFilm(const Scene& scene, const RenderSettings& settings) {
    return FilmAccumulator(scene.film.width, scene.film.height, entryOf(settings.integrator).biasWeight(settings),
                           settings.slice);
}

}  // namespace spbpm
