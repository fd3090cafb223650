// spbpm.load and spbpm.Scene: a scene file read and validated, its settings
// and its effects analysis; scene errors as spbpm.SceneError, which carries
// the file, line, column and key apart.
#include <pybind11/eval.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include "core/scene_error.h"
#include "output/provenance.h"
#include "python/bindings.h"
#include "scene/effect_analysis.h"

namespace spbpm::python {
namespace {

py::list effectNames(Effects effects) {
    py::list names;
    for (int c = 0; c < kLightComponents; ++c)
        if (effects.has(LightComponent(c))) names.append(std::string(toString(LightComponent(c))));
    return names;
}

}  // namespace

py::dict settingsDict(const RenderSettings& settings) {
    return py::module_::import("json").attr("loads")(settingsJson(settings));
}

namespace {

py::dict effectsDict(const Scene& scene, Effects requested) {
    const EffectAnalysis analysis = analyzeEffects(scene);
    py::dict reasons;
    for (int c = 0; c < kLightComponents; ++c) reasons[py::str(std::string(toString(LightComponent(c))))] = analysis.reason[size_t(c)];
    py::dict d;
    d["possible"] = effectNames(analysis.possible);
    d["active"] = effectNames(analysis.active(requested));
    d["reasons"] = reasons;
    d["summary"] = describeEffects(analysis, requested);
    return d;
}

LoadedScene load(const std::filesystem::path& path, const SceneDefines& defines, const py::kwargs& overrides) {
    const SceneNode layer = settingsLayer(overrides, "spbpm.load");
    py::gil_scoped_release unlocked;  // a large scene reads for seconds
    LoadedScene loaded{path.string(), defines, Scene::load(path.string(), defines), {}};
    loaded.settings = RenderSettings::ofScene(*loaded.scene);
    loaded.settings.read(layer);
    return loaded;
}

py::handle gSceneErrorType;  // spbpm.SceneError (the module holds it)

void raiseSceneError(const SceneError& e) {
    py::object error = gSceneErrorType(e.what());
    error.attr("file") = e.where().file;
    error.attr("line") = e.where().line;
    error.attr("column") = e.where().column;
    error.attr("key") = e.key();
    error.attr("reason") = e.reason();
    PyErr_SetObject(gSceneErrorType.ptr(), error.ptr());
}

}  // namespace

void bindScene(py::module_& m) {
    py::exec(R"(
class SceneError(ValueError):
    """A scene, a file it names, or a setting is wrong: file, line, column
    (1-based; 0 when unknown), key and reason say where and why."""
    file = ""
    line = 0
    column = 0
    key = ""
    reason = ""
)", m.attr("__dict__"));
    gSceneErrorType = m.attr("SceneError");
    gSceneErrorType.attr("__module__") = "spbpm";
    py::register_local_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const SceneError& e) {
            raiseSceneError(e);
        }
    });

    py::class_<LoadedScene>(m, "Scene", "A scene read and validated by spbpm.load.")
        .def_readonly("path", &LoadedScene::path, "The scene file.")
        .def_property_readonly("width", [](const LoadedScene& s) { return s.scene->film.width; }, "The film's width in pixels.")
        .def_property_readonly("height", [](const LoadedScene& s) { return s.scene->film.height; }, "The film's height in pixels.")
        .def_property_readonly("settings", [](const LoadedScene& s) { return settingsDict(s.settings); },
                               "Every render setting by its key: the scene's render block under load()'s overrides.")
        .def_property_readonly("effects", [](const LoadedScene& s) { return effectsDict(*s.scene, s.settings.effects); },
                               "The effects analysis: the light components the scene can produce (possible), those a "
                               "render computes (active), why (reasons, by component) and the summary line.")
        .def("__repr__", [](const LoadedScene& s) {
            return "<spbpm.Scene '" + s.path + "' " + std::to_string(s.scene->film.width) + "x" +
                   std::to_string(s.scene->film.height) + ">";
        });

    m.def("load", &load, py::arg("path"), py::kw_only(), py::arg("defines") = SceneDefines{},
          R"(Reads and validates a scene: YAML, or Mitsuba 3 XML (.xml).

defines: an XML scene's $NAMEs, over its <default>s (as mitsuba -D).
**overrides: render settings over the scene's render block (time_limit,
accuracy, iterations, integrator, method, seed, effects, ...).
Raises SceneError naming the file, line and key of what is wrong.)");
}

}  // namespace spbpm::python
