// The morning report: OUTPUT_DIR/report.html for a person (a thumbnail or the
// live preview, the accuracy reached against the target, the time, the rays,
// the convergence plot and what stopped each job; for a job with a reference,
// the pictures of report_pictures.h and the check's verdict; the trend over
// earlier runs) and report.json with the same for programs. One self-contained
// file, rewritten after every job, so that it is current whenever the night ends.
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
