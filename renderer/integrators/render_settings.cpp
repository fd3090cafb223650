#include "integrators/render_settings.h"
#include "core/scene_node.h"
#include "scene/scene.h"

namespace spbpm {

RenderSettings RenderSettings::ofScene(const Scene& scene) {
    RenderSettings s;
    if (scene.renderBlock) s.read(*scene.renderBlock);
    return s;
}

void RenderSettings::read(const SceneNode& layer) {
    integrator = layer.getEnum("integrator", integrator, kIntegratorNames);
    TraceSettings::read(layer);
    spbpm.read(layer);
    layer.finish();
}

std::string RenderSettings::text() const {
    return "integrator " + std::string(kIntegratorNames.name(integrator)) + " " + TraceSettings::text() + " " + spbpm.text();
}

}  // namespace spbpm
