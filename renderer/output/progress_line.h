// The one-line account of a running render: the progress display of `spbpm
// render` and the lines of a batch job's log.
#pragma once
#include <optional>
#include <string>
#include "integrators/common/render_stats.h"

namespace spbpm {

/// "spbpm  it 640  12.3s  5.20M rays/s (2.10M fwd/s)  err 3.10%  ~40s left to 2.00%";
/// the time left (from the fitted cost curve) only with a target.
std::string progressLine(const RenderStats& stats, std::optional<double> target);

/// The seconds still needed to reach `target`, from the cost curve fitted to
/// the history; none without a target or before there is a fit.
std::optional<double> secondsLeftTo(const RenderStats& stats, std::optional<double> target);

/// The same account for programs (`--progress json`), one JSON object on one
/// line: {"seconds", "iterations", "estimated_error", "target", "seconds_left",
/// "rays", "stop_reason"}; a number not known yet is null, and stop_reason is
/// null until the render has stopped.
std::string progressJson(const RenderStats& stats, std::optional<double> target, bool stopped);

/// A relative error as a percentage, "3.10%"; `missing` where it is not finite
/// (not yet estimated).
std::string percentText(double error, const std::string& missing = "-");

/// A count with an SI suffix: 950, 12.3k, 4.56M, 7.89G.
std::string withSiSuffix(double v);

}  // namespace spbpm
