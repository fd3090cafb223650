// A queue's memory of its earlier runs: OUTPUT_DIR/trend.jsonl, one JSON line
// appended each time a job finishes a render (with the commit of the spbpm
// that made it and, with --check, its error against its reference), so that
// the report can show each job's error and time over the runs. Lines are only
// ever appended; one cut short by a crash is skipped when read.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>
#include "jobs/journal.h"
#include "jobs/queue.h"

namespace spbpm {

struct TrendPoint {
    std::string job, ended, commit;  // ended: local time, as in the journal
    double seconds = 0, estimatedError = 0;
    int64_t iterations = 0;
    std::optional<CheckResult> check;
    std::string verdict;  // verdictOf the record
};

/// The most recent runs a report draws.
constexpr size_t kTrendRuns = 20;

std::string trendPath(const Queue& queue);

/// The point of a job's record, just finished (and checked).
TrendPoint trendPointOf(const std::string& job, const JobRecord& record);
/// Appends it. Throws std::runtime_error naming the file when it cannot be written.
void appendTrendPoint(const Queue& queue, const TrendPoint& point);
/// Every job's points, oldest first.
std::map<std::string, std::vector<TrendPoint>> readTrend(const Queue& queue);

/// The last kTrendRuns points' error (against the reference where checked,
/// else the estimate) and time, as two small SVG charts side by side; "" for
/// fewer than two points.
std::string trendSvg(const std::vector<TrendPoint>& points);

}  // namespace spbpm
