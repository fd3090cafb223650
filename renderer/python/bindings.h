// The parts of the Python module _spbpm (module.cpp puts them together), and
// what they share: NumPy arrays of images, and settings from keyword arguments.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <memory>
#include <string>
#include "core/image.h"
#include "core/scene_node.h"
#include "integrators/render_settings.h"
#include "scene/scene.h"

namespace spbpm::python {

namespace py = pybind11;

/// What spbpm.load gives: a scene, and its settings (the scene file's
/// `render:` block under load's keyword arguments).
struct LoadedScene {
    std::string path;
    SceneDefines defines;
    std::shared_ptr<const Scene> scene;
    RenderSettings settings;
};

void bindScene(py::module_& m);
void bindRender(py::module_& m);
void bindImages(py::module_& m);
void bindBatch(py::module_& m);

/// An H x W x 3 float32 array of the image (a copy).
py::array_t<float> toArray(const FloatImage& image);
/// An H x W float32 array of one plane of `width` values a row.
py::array_t<float> toArray(const std::vector<float>& plane, int width, int height);
/// The image an H x W x 3 array holds (any float type: converted); throws
/// std::invalid_argument, naming `what`, for another shape.
FloatImage toImage(const py::array& array, const std::string& what);

/// Every render setting by its key, as the scene-format docs name them.
py::dict settingsDict(const RenderSettings& settings);

/// A settings layer (integrators/render_settings.h) from keyword arguments:
/// numbers, strings, booleans, and lists (effects); None leaves a setting
/// unset. Its errors read "SOURCE: KEY: ...", SOURCE being the function's name.
SceneNode settingsLayer(const py::kwargs& values, const std::string& source);

}  // namespace spbpm::python
