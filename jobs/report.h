// The morning report: OUTPUT_DIR/report.html for a person (a thumbnail, the
// accuracy reached against the target, the time, the rays, the convergence plot
// and what stopped each job) and report.json with the same for programs.
// Rewritten after every job, so that it is current whenever the night ends.
#pragma once
#include <string>
#include <vector>
#include "jobs/job_summary.h"

namespace spbpm {

void writeReport(const Queue& queue, const std::vector<JobSummary>& jobs);

/// The two documents, as text (what writeReport writes).
std::string reportJson(const Queue& queue, const std::vector<JobSummary>& jobs);
std::string reportHtml(const Queue& queue, const std::vector<JobSummary>& jobs);

}  // namespace spbpm
