# Participating media: phase functions, homogeneous and OpenVDB media, majorants
# and tracking. The only module that includes OpenVDB (its headers are slow to
# compile), and only in density_grid.cpp and the lookup bench (tools/grid_lookup_bench.cpp).
add_library(spbpm_media STATIC
  phase_function.cpp
  sparse_grid.cpp
  majorant.cpp
  homogeneous_medium.cpp
  grid_medium.cpp
  registry.cpp
  density_grid.cpp
  vol_file.cpp
  emitter_sampler.cpp
  volume_emission.cpp
)
target_include_directories(spbpm_media PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(spbpm_media PUBLIC spbpm_core PRIVATE OpenVDB::openvdb)

# spbpm-make-smoke OUT.vdb [--seed N]: writes the procedural smoke cloud of
# scenes/smoke/smoke.vdb.
add_executable(spbpm-make-smoke tools/make_smoke.cpp)
target_link_libraries(spbpm-make-smoke PRIVATE spbpm_media CLI11::CLI11)

# spbpm-make-sparse OUT.vdb --kind blobs|deck: the sparse volumes of
# bench/sparse_volumes.py (two distant blobs; a deck of cloud of 1e8 voxels).
add_executable(spbpm-make-sparse tools/make_sparse.cpp)
target_link_libraries(spbpm-make-sparse PRIVATE spbpm_media CLI11::CLI11)

# spbpm-bench-grid-lookup FILE.vdb...: spbpm's sparse grid against OpenVDB's own
# tree and accessor, ns per lookup (a bench; here since it includes OpenVDB).
add_executable(spbpm-bench-grid-lookup tools/grid_lookup_bench.cpp)
target_link_libraries(spbpm-bench-grid-lookup PRIVATE spbpm_media CLI11::CLI11 OpenVDB::openvdb)
