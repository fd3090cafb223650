# spbpm_core: the vocabulary every module shares (vectors, colours, transforms,
# random numbers, and the validating scene-file node). The media module builds
# on it, and the renderer on both.
set(SPBPM_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.cpp)
add_custom_target(spbpm_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUTPUT=${SPBPM_BUILD_INFO}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/core/build_info.cmake
  BYPRODUCTS ${SPBPM_BUILD_INFO}
  COMMENT "spbpm's version and commit")
add_library(spbpm_core STATIC
  core/transform.cpp
  core/stratified_sequence.cpp
  core/colour_matching.cpp
  core/blackbody.cpp
  core/scene_node.cpp
  core/scene_value.cpp
  ${SPBPM_BUILD_INFO}
)
add_dependencies(spbpm_core spbpm_build_info)
target_include_directories(spbpm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spbpm_core PUBLIC yaml-cpp)

# The renderer library: every step of the method, and the spbpm command on top.
add_library(spbpm_renderer STATIC
  scene/camera.cpp
  scene/scene_loader.cpp
  scene/effect_analysis.cpp
  scene/scene_file.cpp
  scene/pixel_filter.cpp
  scene/mitsuba/xml_document.cpp
  scene/mitsuba/plugin.cpp
  scene/mitsuba/translate.cpp
  scene/mitsuba/spectrum.cpp
  geometry/shape.cpp
  geometry/shape_factories.cpp
  geometry/mesh_file.cpp
  geometry/ply_file.cpp
  geometry/serialized_file.cpp
  geometry/geometry.cpp
  geometry/convex_polygon.cpp
  textures/texture.cpp
  textures/image_file.cpp
  textures/bitmap_texture.cpp
  textures/checkerboard_texture.cpp
  materials/diffuse.cpp
  materials/principled.cpp
  materials/dielectric.cpp
  materials/thin_dielectric.cpp
  materials/conductor.cpp
  materials/microfacet.cpp
  materials/rough_conductor.cpp
  materials/rough_dielectric.cpp
  materials/plastic_layers.cpp
  materials/rough_plastic.cpp
  materials/smooth_plastic.cpp
  materials/mixed_material.cpp
  materials/mask.cpp
  materials/perturbed_material.cpp
  materials/normal_map.cpp
  materials/bump_map.cpp
  materials/blend_bsdf.cpp
  materials/registry.cpp
  lights/area_light.cpp
  lights/point_lights.cpp
  lights/infinite_lights.cpp
  lights/environment_map.cpp
  lights/light_sampler.cpp
  lights/medium_light.cpp
  lights/registry.cpp
  integrators/common/direct_light.cpp
  integrators/common/media_tracing.cpp
  integrators/common/path_radiance.cpp
  integrators/common/trace_settings.cpp
  integrators/path/path_tracer.cpp
  integrators/spbpm/backward_pass.cpp
  integrators/spbpm/surface_kernel.cpp
  integrators/spbpm/beam_kernel.cpp
  integrators/spbpm/surface_photon_map.cpp
  integrators/spbpm/map_set.cpp
  integrators/spbpm/synchronous_group.cpp
  integrators/spbpm/volume_photon_map.cpp
  integrators/spbpm/spbpm_integrator.cpp
  integrators/spbpm/spbpm_settings.cpp
  integrators/spbpm/phase_mix.cpp
  integrators/spbpm/pilot.cpp
  integrators/spbpm/technique_budget.cpp
  integrators/render_settings.cpp
  integrators/registry.cpp
  integrators/render_loop.cpp
  parallel/parallel_method.cpp
  parallel/pixel_masks.cpp
  film/film_accumulator.cpp
  film/film_state.cpp
  film/error_estimate.cpp
  film/accuracy.cpp
  output/atomic_file.cpp
  output/checkpoint.cpp
  output/render_outputs.cpp
  output/live_preview.cpp
  output/cost_curve.cpp
  output/exr.cpp
  output/png.cpp
  output/progress_line.cpp
  output/provenance.cpp
  output/timestamp.cpp
  output/stats_json.cpp
)
target_include_directories(spbpm_renderer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(spbpm_renderer PUBLIC SPBPM_CONFIG_DIR="${SPBPM_CONFIG_DIR}")
target_link_libraries(spbpm_renderer
  PUBLIC spbpm_core spbpm_media embree TBB::tbb Threads::Threads
  PRIVATE tinyobjloader::tinyobjloader pugixml::pugixml ZLIB::ZLIB OpenEXR::OpenEXR PNG::PNG PkgConfig::OCIO nlohmann_json::nlohmann_json
          OpenSSL::Crypto
  ${CMAKE_DL_LIBS})

# OpenImageIO in a module of its own, loaded when a scene first reads an image
# (textures/image_module.h): linked in, its libraries cost every process 130 MB.
add_library(spbpm_image_module MODULE textures/image_module.cpp)
target_include_directories(spbpm_image_module PRIVATE $<TARGET_PROPERTY:spbpm_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(spbpm_image_module PRIVATE PkgConfig::OIIO)
add_dependencies(spbpm_renderer spbpm_image_module)
set_source_files_properties(textures/image_file.cpp PROPERTIES
  COMPILE_DEFINITIONS "SPBPM_IMAGE_MODULE=\"$<TARGET_FILE:spbpm_image_module>\"")

# The command also runs batches: spbpm_jobs (in jobs/) builds on this library.
add_executable(spbpm app/main.cpp)
target_link_libraries(spbpm PRIVATE spbpm_renderer spbpm_jobs CLI11::CLI11)
