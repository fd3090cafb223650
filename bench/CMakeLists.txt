# Benchmarks: programs that print figures (never timed unit tests).
add_executable(spbpm-bench-throughput throughput.cpp)
target_link_libraries(spbpm-bench-throughput PRIVATE spbpm_renderer CLI11::CLI11)
