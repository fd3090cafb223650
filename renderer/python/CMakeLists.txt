# The Python package spbpm (docs/python.md): the extension _spbpm, made of this
# folder's bindings over the renderer and the batch runner, and the package's
# Python files beside it, laid out as build/python/spbpm, so that
# PYTHONPATH=build/python imports it. setup.py builds and installs the same with pip.
set(SPBPM_PYTHON_PACKAGE ${PROJECT_BINARY_DIR}/python/spbpm)
pybind11_add_module(spbpm_python MODULE
  module.cpp
  conversions.cpp
  scene_binding.cpp
  render_binding.cpp
  image_binding.cpp
  batch_binding.cpp
)
set_target_properties(spbpm_python PROPERTIES OUTPUT_NAME _spbpm LIBRARY_OUTPUT_DIRECTORY ${SPBPM_PYTHON_PACKAGE})
target_include_directories(spbpm_python PRIVATE ${PROJECT_SOURCE_DIR}/renderer ${PROJECT_SOURCE_DIR})
target_link_libraries(spbpm_python PRIVATE spbpm_renderer spbpm_jobs)
target_compile_definitions(spbpm_python PRIVATE SPBPM_COMMAND="$<TARGET_FILE:spbpm>")
# The renderer's own symbols stay inside the extension.
target_link_options(spbpm_python PRIVATE -Wl,--exclude-libs,ALL)
add_dependencies(spbpm_python spbpm)

foreach(file __init__.py _spbpm.pyi py.typed)
  configure_file(spbpm/${file} ${SPBPM_PYTHON_PACKAGE}/${file} COPYONLY)
endforeach()
