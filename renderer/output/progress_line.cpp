#include "output/progress_line.h"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include "output/cost_curve.h"
#include "output/json_number.h"

namespace spbpm {

std::string withSiSuffix(double v) {
    char buf[32];
    if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.2fG", v / 1e9);
    else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

std::string percentText(double error, const std::string& missing) {
    if (!std::isfinite(error)) return missing;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f%%", 100 * error);
    return buf;
}

std::optional<double> secondsLeftTo(const RenderStats& s, std::optional<double> target) {
    const auto curve = target ? fitCostCurve(s.history) : std::nullopt;
    if (!curve) return std::nullopt;
    return std::max(0.0, curve->secondsFor(*target) - s.seconds);
}

std::string progressLine(const RenderStats& s, std::optional<double> target) {
    const double t = std::max(s.seconds, 1e-9);
    char left[48] = "", line[256];
    if (auto seconds = secondsLeftTo(s, target))
        std::snprintf(left, sizeof left, "  ~%.0fs left to %.2f%%", *seconds, 100 * *target);
    std::snprintf(line, sizeof line, "%s  it %lld  %.1fs  %s rays/s (%s fwd/s)  err %s%s", s.integrator.c_str(),
                  (long long)s.iterations, s.seconds, withSiSuffix(double(s.counts.totalRays()) / t).c_str(),
                  withSiSuffix(double(s.counts.forwardRays) / t).c_str(), percentText(s.estimatedError).c_str(), left);
    return line;
}

std::string progressJson(const RenderStats& s, std::optional<double> target, bool stopped) {
    const auto orNull = [](std::optional<double> v) { return v ? numberOrNull(*v) : nlohmann::json(); };
    const nlohmann::ordered_json j = {{"seconds", s.seconds},
                              {"iterations", s.iterations},
                              {"estimated_error", numberOrNull(s.estimatedError)},
                              {"target", orNull(target)},
                              {"seconds_left", orNull(secondsLeftTo(s, target))},
                              {"rays", s.counts.totalRays()},
                              {"stop_reason", stopped ? nlohmann::json(s.stopReason) : nlohmann::json()}};
    return j.dump();
}

}  // namespace spbpm
