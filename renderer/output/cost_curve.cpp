#include "output/cost_curve.h"
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace spbpm {

double CostCurve::secondsFor(double error) const { return std::pow(c / error, 1 / b); }

std::optional<CostCurve> fitCostCurve(const std::vector<HistoryPoint>& history) {
    if (history.empty()) return std::nullopt;
    const double settled = 0.1 * history.back().seconds;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const HistoryPoint& h : history) {
        if (h.seconds < settled || !(h.seconds > 0) || !std::isfinite(h.estimatedError) || !(h.estimatedError > 0))
            continue;
        const double x = std::log(h.seconds), y = std::log(h.estimatedError);
        n += 1;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    const double det = n * sxx - sx * sx;
    if (n < 3 || !(det > 0)) return std::nullopt;
    const double slope = (n * sxy - sx * sy) / det;  // log error = log c - b log t
    if (!(slope < 0)) return std::nullopt;
    return CostCurve{std::exp((sy - slope * sx) / n), -slope};
}

std::vector<CostRow> costTable(const std::vector<HistoryPoint>& history, const std::optional<CostCurve>& curve,
                               const std::vector<double>& accuracies) {
    std::vector<CostRow> rows;
    auto first = std::find_if(history.begin(), history.end(), [](const HistoryPoint& h) { return std::isfinite(h.estimatedError); });
    for (double a : accuracies) {
        CostRow row{a};
        auto reached = std::find_if(first, history.end(), [&](const HistoryPoint& h) { return h.estimatedError <= a; });
        // Measured only where the estimate crossed a: one already below it when
        // it first existed says only that the time was shorter.
        if (reached != history.end() && reached != first) {
            row.seconds = reached->seconds;
            row.measured = row.known = true;
        } else if (curve) {
            row.seconds = curve->secondsFor(a);
            row.known = true;
        }
        rows.push_back(row);
    }
    return rows;
}

namespace {

std::string format(const char* fmt, double a, double b = 0, double c = 0, double d = 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
    return buf;
}

}  // namespace

std::string costPlotSvg(const std::vector<HistoryPoint>& history, const std::optional<CostCurve>& curve,
                        const std::vector<CostRow>& table, std::optional<double> target) {
    // The axes span every point, the table's times and accuracies, and the target.
    double t0 = INFINITY, t1 = 0, e0 = INFINITY, e1 = 0;
    auto extend = [&](double t, double e) {
        if (t > 0 && std::isfinite(t)) t0 = std::min(t0, t), t1 = std::max(t1, t);
        if (e > 0 && std::isfinite(e)) e0 = std::min(e0, e), e1 = std::max(e1, e);
    };
    for (const HistoryPoint& h : history) extend(h.seconds, h.estimatedError);
    for (const CostRow& r : table) extend(r.known ? r.seconds : NAN, r.accuracy);
    if (target) extend(NAN, *target);
    if (!(t1 > t0)) t0 = 0.5 * t1, t1 = 2 * std::max(t1, 1.0);
    if (!(e1 > e0)) e0 = 0.5 * e1, e1 = 2 * std::max(e1, 1e-3);
    const double W = 640, H = 420, L = 70, R = 20, T = 30, B = 50;
    auto X = [&](double t) { return L + (W - L - R) * std::log(t / t0) / std::log(t1 / t0); };
    auto Y = [&](double e) { return H - B - (H - T - B) * std::log(e / e0) / std::log(e1 / e0); };

    std::string svg = format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\" font-family=\"sans-serif\" font-size=\"12\">", W, H, W, H);
    svg += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
    svg += format("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>", L, H - B, W - R, H - B);
    svg += format("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>", L, T, L, H - B);
    svg += format("<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">seconds (log)</text>", (L + W - R) / 2, H - 12);
    svg += format("<text x=\"16\" y=\"%g\" transform=\"rotate(-90 16 %g)\" text-anchor=\"middle\">estimated error (log)</text>",
                  (T + H - B) / 2, (T + H - B) / 2);
    for (double t = std::pow(10, std::floor(std::log10(t0))); t <= t1 * 1.0001; t *= 10)
        if (t >= t0 * 0.9999)
            svg += format("<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%g</text>", X(t), H - B + 16, t);
    for (const CostRow& r : table) {
        svg += format("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#bbb\" stroke-dasharray=\"4 3\"/>", L, Y(r.accuracy),
                      W - R, Y(r.accuracy));
        svg += format("<text x=\"%g\" y=\"%g\" text-anchor=\"end\">%g%%</text>", L - 4, Y(r.accuracy) + 4, 100 * r.accuracy);
        if (r.known)  // filled: measured; hollow: extrapolated
            svg += format("<circle cx=\"%g\" cy=\"%g\" r=\"4\" stroke=\"#ff7f0e\" stroke-width=\"2\" ", X(r.seconds),
                          Y(r.accuracy)) +
                   (r.measured ? "fill=\"#ff7f0e\"/>" : "fill=\"white\"/>");
    }
    if (target)
        svg += format("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#d62728\" stroke-width=\"2\"/>", L, Y(*target), W - R,
                      Y(*target)) +
               format("<text x=\"%g\" y=\"%g\" text-anchor=\"end\" fill=\"#d62728\">target %g%%</text>", W - R, Y(*target) - 5,
                      100 * *target);
    std::string points;
    for (const HistoryPoint& h : history)
        if (h.seconds > 0 && std::isfinite(h.estimatedError) && h.estimatedError > 0)
            points += format("%.1f,%.1f ", X(h.seconds), Y(h.estimatedError));
    svg += "<polyline points=\"" + points + "\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"2\"/>";
    if (curve)
        svg += format("<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#2ca02c\" stroke-dasharray=\"6 4\"/>", X(t0),
                      Y(curve->c * std::pow(t0, -curve->b)), X(t1), Y(curve->c * std::pow(t1, -curve->b))) +
               format("<text x=\"%g\" y=\"%g\" fill=\"#2ca02c\">fit: error = %.3g t^-%.2f</text>", L + 10, T + 14, curve->c, curve->b);
    return svg + "</svg>\n";
}

}  // namespace spbpm
