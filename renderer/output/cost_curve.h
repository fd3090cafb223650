// What accuracy costs in time: the render's estimated error against time,
// fitted as error = c * t^-b (least squares in log-log; b is 1/2 for a
// converging unbiased estimator, less while a bias still shrinks), and read
// back as the time a target takes.
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "integrators/common/render_stats.h"

namespace spbpm {

struct CostCurve {
    double c = 0, b = 0;
    /// Seconds at which the fitted error reaches `error`.
    double secondsFor(double error) const;
};

/// The fit over the history points with an estimate, after the first tenth of
/// the render's time (the estimate settles there); none with fewer than three
/// such points or a curve that does not fall.
std::optional<CostCurve> fitCostCurve(const std::vector<HistoryPoint>& history);

/// One row of the cost table: an accuracy and the time it took (measured: the
/// first history point at or below it, after one above it) or would take
/// (from the fit, which also stands for accuracies the estimate was already
/// below when it first existed).
struct CostRow {
    double accuracy = 0, seconds = 0;
    bool measured = false, known = false;
};
std::vector<CostRow> costTable(const std::vector<HistoryPoint>& history, const std::optional<CostCurve>& curve,
                               const std::vector<double>& accuracies);

/// A log-log SVG plot: the estimated error over time, the fit, the table's
/// accuracies and the target (if any) as horizontal lines.
std::string costPlotSvg(const std::vector<HistoryPoint>& history, const std::optional<CostCurve>& curve,
                        const std::vector<CostRow>& table, std::optional<double> target);

}  // namespace spbpm
