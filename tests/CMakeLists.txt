# The test suite: Catch2 v2 cases, each registered with ctest.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(spbpm_test_main OBJECT main.cpp)
target_link_libraries(spbpm_test_main PUBLIC Catch2::Catch2)
# Catch's own runner, the slowest file of the suite to compile: neither
# optimized nor instrumented, since it is not what the tests test.
target_compile_options(spbpm_test_main PRIVATE -O0 -fno-sanitize=all)

add_executable(spbpm_tests
  test_output.cpp
  test_sampling.cpp
  test_stratified_sequence.cpp
  test_microfacet.cpp
  test_scene_loading.cpp
  test_mitsuba_scenes.cpp
  test_textures.cpp
  test_pixel_filter.cpp
  test_furnaces.cpp
  test_cornell_agreement.cpp
  test_photon_map.cpp
  test_scale_invariance.cpp
  test_surface_kernel.cpp
  test_light_types.cpp
  test_stats_json.cpp
  test_media.cpp
  test_path_mis.cpp
  test_phase_mix.cpp
  test_technique_budget.cpp
  test_density_grid.cpp
  test_vol_grid.cpp
  test_sparse_grid.cpp
  test_emitting_media.cpp
  test_parallel.cpp
  test_accuracy.cpp
  test_cost_curve.cpp
  test_checkpoint.cpp
  test_split.cpp
  test_effects.cpp
  test_hard_cases.cpp
  test_exact_rooms.cpp
  test_batch.cpp
)
target_link_libraries(spbpm_tests PRIVATE spbpm_test_main spbpm_renderer spbpm_jobs Catch2::Catch2
  nlohmann_json::nlohmann_json
  OpenEXR::OpenEXR PNG::PNG PkgConfig::OCIO)
target_compile_definitions(spbpm_tests PRIVATE
  SPBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPBPM_BINARY="$<TARGET_FILE:spbpm>")
# Catch's header, parsed once for every test file.
target_precompile_headers(spbpm_tests PRIVATE <catch2/catch.hpp>)
# The batch tests run the spbpm command itself (not in a fuzzing build: its
# part of the suite, scripts/test.sh, has no batch test).
if(NOT SPBPM_FUZZ)
  add_dependencies(spbpm_tests spbpm)
endif()
catch_discover_tests(spbpm_tests)

# The map-sharing tests alone, for the ThreadSanitizer build (scripts/test.sh),
# which needs neither the rest of the suite nor the spbpm command.
add_executable(spbpm_parallel_tests EXCLUDE_FROM_ALL test_parallel.cpp)
target_link_libraries(spbpm_parallel_tests PRIVATE spbpm_test_main spbpm_renderer Catch2::Catch2)
target_compile_definitions(spbpm_parallel_tests PRIVATE SPBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The Python module's tests (pytest), a ctest test per file, importing the
# package from this build folder.
if(SPBPM_BUILD_PYTHON)
  file(GLOB SPBPM_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test ${SPBPM_PYTHON_TESTS})
    get_filename_component(name ${test} NAME_WE)
    add_test(NAME python_${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SPBPM_TEST_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endforeach()
endif()

# The short regression queue, from a clean folder (so that every ctest renders
# afresh), checked against the Mitsuba references: exit status 5 on a regression.
set(SPBPM_REGRESSION_DIR "${CMAKE_BINARY_DIR}/regression-quick")
add_test(NAME regression_quick_clean COMMAND ${CMAKE_COMMAND} -E rm -rf "${SPBPM_REGRESSION_DIR}")
add_test(NAME regression_quick
  COMMAND spbpm batch "${PROJECT_SOURCE_DIR}/configs/regression-quick.yaml" --check --output-dir "${SPBPM_REGRESSION_DIR}")
set_tests_properties(regression_quick_clean PROPERTIES FIXTURES_SETUP regression_quick)
set_tests_properties(regression_quick PROPERTIES FIXTURES_REQUIRED regression_quick)
