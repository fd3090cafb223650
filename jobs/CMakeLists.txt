# spbpm_jobs: the batch runner (`spbpm batch`): queue files, the journal, a
# process per job with checkpoints, the morning report, and the Slurm backend
# (split renders and their merge).
add_library(spbpm_jobs STATIC
  queue.cpp
  journal.cpp
  job_process.cpp
  job_summary.cpp
  report.cpp
  report_pictures.cpp
  trend.cpp
  junit_report.cpp
  batch.cpp
  split_job.cpp
  slurm_backend.cpp
)
target_include_directories(spbpm_jobs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(spbpm_jobs PUBLIC spbpm_renderer PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml OpenSSL::Crypto)
