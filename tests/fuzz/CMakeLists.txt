# libFuzzer targets (SPBPM_FUZZ=ON, clang only): the scene loader (YAML and
# Mitsuba XML), the mesh readers and the VDB reader. scripts/fuzz.sh configures build-fuzz, builds and runs them.
add_executable(spbpm-fuzz-scene-loader fuzz_scene_loader.cpp)
target_link_libraries(spbpm-fuzz-scene-loader PRIVATE spbpm_renderer)
add_executable(spbpm-fuzz-mitsuba-scene fuzz_scene_loader.cpp)
target_link_libraries(spbpm-fuzz-mitsuba-scene PRIVATE spbpm_renderer)
target_compile_definitions(spbpm-fuzz-mitsuba-scene PRIVATE SPBPM_FUZZ_SCENE_FILE="fuzz/scene.xml")
add_executable(spbpm-fuzz-mesh-reader fuzz_mesh_reader.cpp)
target_link_libraries(spbpm-fuzz-mesh-reader PRIVATE spbpm_renderer)
add_executable(spbpm-fuzz-vdb-reader fuzz_vdb_reader.cpp)
target_link_libraries(spbpm-fuzz-vdb-reader PRIVATE spbpm_media)
foreach(target spbpm-fuzz-scene-loader spbpm-fuzz-mitsuba-scene spbpm-fuzz-mesh-reader spbpm-fuzz-vdb-reader)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
