// OUTPUT_DIR's JUnit XML report (`spbpm batch --junit FILE`), for the CI tools
// that read test results (Jenkins, GitLab, GitHub's test reporters): the queue
// is a test suite, each job a test case. A job that met its target (and, with
// --check, agrees with its reference) passes; a regression found by --check or
// a render short of its target is a <failure>, a failed job an <error>, and a
// job not finished (pending, running, interrupted) is <skipped>: the same
// outcomes that make the batch's exit status nonzero.
#pragma once
#include <string>
#include <vector>
#include "jobs/job_summary.h"

namespace spbpm {

/// checked: the batch ran with --check (without it, as for the exit status,
/// a job's earlier check does not fail it).
std::string junitXml(const Queue& queue, const std::vector<JobSummary>& jobs, bool checked);
/// Writes it to path, atomically; throws std::runtime_error naming path.
void writeJunitReport(const std::string& path, const Queue& queue, const std::vector<JobSummary>& jobs, bool checked);

}  // namespace spbpm
