// The C++ half of the Python package spbpm (docs/python.md): the module
// _spbpm, which spbpm/__init__.py re-exports with what is written in Python.
#include "python/bindings.h"

PYBIND11_MODULE(_spbpm, m) {
    using namespace spbpm::python;
    m.doc() = "spbpm's renderer: scenes, renders, images and queues (import spbpm, not this module).";
    m.attr("command") = SPBPM_COMMAND;  // the spbpm command of this build
    bindScene(m);
    bindRender(m);
    bindImages(m);
    bindBatch(m);
}
