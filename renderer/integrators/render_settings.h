// A render's settings: which integrator, the settings every integrator reads
// and each integrator's own, read from layers of keys applied in order: the
// scene file's `render:` block, a queue's defaults and job entry, the command
// line. Each part reads and validates its own keys (trace_settings.h,
// spbpm_settings.h); every layer may hold any integrator's keys, so that one
// scene renders with either integrator.
//
// Keys of the `render` block:
// | key        | default | range       | meaning                           |
// |------------|---------|-------------|-----------------------------------|
// | integrator | spbpm   | spbpm, spbpm-mis, pt | spbpm-mis: SPBPM and the path tracer weighed by MIS; pt: the plain path tracer |
#pragma once
#include <string>
#include "core/enum_names.h"
#include "integrators/common/trace_settings.h"
#include "integrators/spbpm/spbpm_settings.h"

namespace spbpm {

class Scene;
class SceneNode;

enum class IntegratorType { Spbpm, SpbpmMis, PathTracer };
inline constexpr EnumNames<IntegratorType, 3> kIntegratorNames{
    {{{IntegratorType::Spbpm, "spbpm"}, {IntegratorType::SpbpmMis, "spbpm-mis"}, {IntegratorType::PathTracer, "pt"}}}};

struct RenderSettings : TraceSettings {
    IntegratorType integrator = IntegratorType::Spbpm;
    SpbpmSettings spbpm;

    /// The scene file's `render:` block over the defaults.
    static RenderSettings ofScene(const Scene& scene);
    /// Applies one layer: reads every key it has over *this, and rejects a key
    /// that no part of the settings reads.
    void read(const SceneNode& layer);
    /// Every setting as one line of text, in a fixed order (to tell whether two differ).
    std::string text() const;
};

}  // namespace spbpm
