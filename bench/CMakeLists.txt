# Benchmarks: programs that print figures (never timed unit tests).
add_executable(spbpm-bench-throughput throughput.cpp)
target_link_libraries(spbpm-bench-throughput PRIVATE spbpm_renderer CLI11::CLI11)

add_executable(spbpm-bench-medium-cliff medium_cliff.cpp)
target_link_libraries(spbpm-bench-medium-cliff PRIVATE spbpm_renderer spbpm_media CLI11::CLI11)
target_compile_definitions(spbpm-bench-medium-cliff PRIVATE SPBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(spbpm-bench-grid-tracking grid_tracking.cpp)
target_link_libraries(spbpm-bench-grid-tracking PRIVATE spbpm_renderer spbpm_media CLI11::CLI11)
target_compile_definitions(spbpm-bench-grid-tracking PRIVATE SPBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(spbpm-bench-emitting-media emitting_media.cpp)
target_link_libraries(spbpm-bench-emitting-media PRIVATE spbpm_renderer spbpm_media CLI11::CLI11)
target_compile_definitions(spbpm-bench-emitting-media PRIVATE SPBPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
