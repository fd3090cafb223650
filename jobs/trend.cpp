#include "jobs/trend.h"
#include <fcntl.h>
#include <unistd.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include "core/build_info.h"
#include "output/atomic_file.h"
#include "output/json_number.h"
#include "output/progress_line.h"

namespace spbpm {

namespace {

nlohmann::json toJson(const TrendPoint& p) {
    nlohmann::json j = {{"job", p.job}, {"ended", p.ended}, {"commit", p.commit}, {"seconds", p.seconds},
                        {"iterations", p.iterations}, {"estimated_error", numberOrNull(p.estimatedError)},
                        {"verdict", p.verdict}};
    if (p.check) j["check"] = checkJson(*p.check);
    return j;
}

TrendPoint fromJson(const nlohmann::json& j) {
    TrendPoint p{j.at("job"), j.at("ended"), j.at("commit"), j.at("seconds"), numberOrInfinity(j.at("estimated_error")),
                 j.at("iterations"), std::nullopt, j.at("verdict")};
    if (j.contains("check")) p.check = checkFromJson(j["check"]);
    return p;
}

/// One chart: the values (a NaN or infinity is left out) against the run, the last labelled.
std::string chartSvg(const std::vector<double>& values, const std::string& title, const std::string& lastLabel) {
    constexpr double kW = 220, kH = 90, kLeft = 8, kRight = 8, kTop = 22, kBottom = 10;
    double top = 0;
    for (double v : values)
        if (std::isfinite(v)) top = std::max(top, v);
    if (!(top > 0)) top = 1;
    const auto x = [&](size_t i) { return kLeft + (kW - kLeft - kRight) * double(i) / double(std::max<size_t>(1, values.size() - 1)); };
    const auto y = [&](double v) { return kH - kBottom - (kH - kTop - kBottom) * v / (1.1 * top); };
    std::ostringstream svg;
    svg.precision(4);
    svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"trend\" viewBox=\"0 0 " << kW << ' ' << kH << "\" width=\"" << kW
        << "\" height=\"" << kH << "\"><rect width=\"100%\" height=\"100%\" fill=\"#fafafa\" stroke=\"#ddd\"/>"
        << "<text x=\"6\" y=\"14\" font-size=\"11\" fill=\"#555\">" << title << ": " << lastLabel << "</text>"
        << "<line x1=\"" << kLeft << "\" x2=\"" << kW - kRight << "\" y1=\"" << y(0) << "\" y2=\"" << y(0)
        << "\" stroke=\"#ccc\"/><polyline fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\" points=\"";
    for (size_t i = 0; i < values.size(); ++i)
        if (std::isfinite(values[i])) svg << x(i) << ',' << y(values[i]) << ' ';
    svg << "\"/>";
    for (size_t i = 0; i < values.size(); ++i)
        if (std::isfinite(values[i])) svg << "<circle r=\"2.5\" fill=\"#1f77b4\" cx=\"" << x(i) << "\" cy=\"" << y(values[i]) << "\"/>";
    return svg.str() + "</svg>";
}

}  // namespace

std::string trendPath(const Queue& queue) { return (std::filesystem::path(queue.outputDir) / "trend.jsonl").string(); }

TrendPoint trendPointOf(const std::string& job, const JobRecord& r) {
    return {job, r.ended, spbpmCommit(), r.seconds, r.estimatedError, r.iterations, r.check, verdictOf(r)};
}

void appendTrendPoint(const Queue& queue, const TrendPoint& point) {
    const std::string path = trendPath(queue);
    // A line a crash cut short is ended first, so that it alone is lost.
    const auto text = readFileText(path);
    const std::string line = (text && !text->empty() && text->back() != '\n' ? "\n" : "") + toJson(point).dump() + "\n";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    const bool written = fd >= 0 && ::write(fd, line.data(), line.size()) == ssize_t(line.size()) && ::fsync(fd) == 0;
    const int error = errno;
    if (fd >= 0) ::close(fd);
    if (!written) throw std::runtime_error("cannot append to '" + path + "': " + std::strerror(error));
}

std::map<std::string, std::vector<TrendPoint>> readTrend(const Queue& queue) {
    std::map<std::string, std::vector<TrendPoint>> trend;
    std::istringstream lines(readFileText(trendPath(queue)).value_or(""));
    for (std::string line; std::getline(lines, line);) {
        try {
            TrendPoint p = fromJson(nlohmann::json::parse(line));
            trend[p.job].push_back(std::move(p));
        } catch (const std::exception&) {  // a line cut short by a crash
        }
    }
    return trend;
}

std::string trendSvg(const std::vector<TrendPoint>& all) {
    if (all.size() < 2) return "";
    const std::vector<TrendPoint> points(all.end() - std::ptrdiff_t(std::min(all.size(), kTrendRuns)), all.end());
    // One kind of error a chart: against the reference when the last run was
    // checked (unchecked runs left out), else the estimates.
    const bool checked = points.back().check.has_value();
    std::vector<double> errors, seconds;
    for (const TrendPoint& p : points) {
        errors.push_back(100 * (!checked ? p.estimatedError : p.check ? p.check->error : NAN));
        seconds.push_back(p.seconds);
    }
    char time[32];
    std::snprintf(time, sizeof time, "%.1f s", seconds.back());
    return chartSvg(errors, checked ? "error vs reference" : "estimated error",
                    percentText(errors.back() / 100, "&ndash;")) +
           chartSvg(seconds, "time", time);
}

}  // namespace spbpm
