#include "jobs/report.h"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include "output/atomic_file.h"
#include "output/json_number.h"
#include "output/cost_curve.h"
#include "output/progress_line.h"
#include "film/error_estimate.h"

namespace spbpm {

namespace {


/// What the report says a job's state is: done splits by whether it met its target.
std::string verdict(const JobSummary& s) {
    const JobRecord& r = s.record;
    if (r.state != JobState::Done) return toString(r.state);
    if (r.check && !r.check->passed()) return "regression";
    return r.metTarget ? "met" : "short";
}

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

nlohmann::json jobJson(const JobSummary& s) {
    const JobRecord& r = s.record;
    nlohmann::json j = {{"name", s.job->name}, {"scene", s.job->scene}, {"priority", s.job->priority},
                        {"state", toString(r.state)}, {"verdict", verdict(s)}, {"attempts", r.attempts},
                        {"reason", r.reason}, {"started", r.started}, {"ended", r.ended},
                        {"target", s.settings.accuracy ? nlohmann::json(*s.settings.accuracy) : nlohmann::json()},
                        {"time_limit", s.settings.timeLimit}};
    if (s.stats) {
        j["estimated_error"] = numberOrNull(s.stats->estimatedError);
        j["seconds"] = s.stats->seconds;
        j["iterations"] = s.stats->iterations;
        j["rays"] = s.stats->counts.totalRays();
        j["forward_rays"] = s.stats->counts.forwardRays;
        j["stop_reason"] = s.stats->stopReason;
    }
    if (r.state == JobState::Done) {
        j["met_target"] = r.metTarget;
        nlohmann::json files = {{"json", fileName(s.files.json)}, {"log", fileName(s.files.log)}};
        if (s.job->outputs.exr) files["exr"] = fileName(s.files.exr);
        if (s.job->outputs.png) files["png"] = fileName(s.files.png);
        j["files"] = files;
    }
    if (r.check) j["check"] = {{"error", numberOrNull(r.check->error)}, {"tolerance", numberOrNull(r.check->tolerance)}, {"passed", r.check->passed()}};
    return j;
}

std::string escape(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string percent(double e) { return percentText(e, "&ndash;"); }

std::string row(const std::string& key, const std::string& valueHtml) {
    return "<tr><th>" + key + "</th><td>" + valueHtml + "</td></tr>";
}

/// What stopped the render, in words.
std::string stopText(const JobSummary& s) {
    const std::string& why = s.stats ? s.stats->stopReason : "";
    if (why == "accuracy") return "reached its accuracy target";
    if (why == "time_limit") return "reached its time limit";
    if (why == "iterations") return "rendered its iterations";
    if (why == "interrupted") return "stopped by a signal (resumes on the next run)";
    return "&ndash;";
}

/// The estimated error against time, once there are two estimates to draw.
std::string convergencePlot(const JobSummary& s) {
    const auto& history = s.stats ? s.stats->history : std::vector<HistoryPoint>{};
    const auto estimated = std::count_if(history.begin(), history.end(),
                                         [](const HistoryPoint& h) { return std::isfinite(h.estimatedError); });
    if (!s.stats) return "";
    if (estimated < 2)
        return "<p class=\"noplot\">No convergence plot: the error is estimated from " +
               std::to_string(kMinIterationsForError) + " iterations on, once a second.</p>";
    return costPlotSvg(history, fitCostCurve(history), {}, s.settings.accuracy);
}

std::string jobCard(const JobSummary& s) {
    const JobRecord& r = s.record;
    const std::string v = verdict(s);
    std::string html = "<section class=\"job " + v + "\"><h2>" + escape(s.job->name) + " <span class=\"badge\">" + v + "</span></h2>";
    html += "<div class=\"body\"><div class=\"thumb\">";
    if (r.state == JobState::Done && s.job->outputs.png && std::filesystem::exists(s.files.png))
        html += "<a href=\"" + escape(fileName(s.files.png)) + "\"><img alt=\"" + escape(s.job->name) + "\" src=\"" +
                escape(fileName(s.files.png)) + "\"></a>";
    else
        html += "<div class=\"noimage\">no image yet</div>";
    html += "</div><table>";
    html += row("scene", "<code>" + escape(s.job->scene) + "</code>");
    const std::string target = s.settings.accuracy ? "target " + percent(*s.settings.accuracy) : "no target";
    if (!s.stats) html += row("accuracy", target);
    if (s.stats) {
        html += row("accuracy", percent(s.stats->estimatedError) + " (" + target + ")");
        char buf[128];
        std::snprintf(buf, sizeof buf, "%.1f s (limit %.0f s), %lld iterations", s.stats->seconds, s.settings.timeLimit,
                      (long long)s.stats->iterations);
        html += row("time", buf);
        html += row("rays", withSiSuffix(double(s.stats->counts.totalRays())) + " (" +
                                withSiSuffix(double(s.stats->counts.forwardRays)) + " forward rays)");
    }
    if (s.stats) html += row("stopped", stopText(s));
    html += row("attempts", std::to_string(r.attempts));
    if (!r.reason.empty()) html += row(r.state == JobState::Failed ? "failed" : "last error", "<span class=\"reason\">" + escape(r.reason) + "</span>");
    if (r.check)
        html += row("check", percent(r.check->error) + " against the reference, at most " + percent(r.check->tolerance) +
                                 (r.check->passed() ? ": ok" : ": <b>regression</b>"));
    if (r.state == JobState::Done) {
        std::string links;
        if (s.job->outputs.exr) links += "<a href=\"" + escape(fileName(s.files.exr)) + "\">EXR</a> ";
        links += "<a href=\"" + escape(fileName(s.files.json)) + "\">JSON</a> <a href=\"" + escape(fileName(s.files.log)) + "\">log</a>";
        html += row("files", links);
    }
    html += "</table><div class=\"plot\">" + convergencePlot(s) + "</div></div>";
    return html + "</section>\n";
}

constexpr const char* kStyle = R"(
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; background: #f6f6f4; }
h1 { margin-bottom: 0.2em; } .meta { color: #666; margin-top: 0; }
.summary span { display: inline-block; margin-right: 1.5em; font-weight: 600; }
.job { background: white; border-left: 6px solid #999; border-radius: 4px; margin: 1.2em 0; padding: 0.8em 1.2em; box-shadow: 0 1px 3px #0002; }
.job h2 { margin: 0.2em 0 0.6em; font-size: 1.3em; }
.badge { font-size: 0.7em; padding: 0.15em 0.6em; border-radius: 1em; color: white; background: #999; vertical-align: middle; }
.met { border-color: #2a9d3a; } .met .badge { background: #2a9d3a; }
.short { border-color: #e0a000; } .short .badge { background: #e0a000; }
.failed, .regression { border-color: #c62828; } .failed .badge, .regression .badge { background: #c62828; }
.running, .interrupted { border-color: #1f77b4; } .running .badge, .interrupted .badge { background: #1f77b4; }
.body { display: flex; gap: 1.5em; align-items: flex-start; flex-wrap: wrap; }
.thumb img { width: 256px; height: auto; display: block; border: 1px solid #ccc; }
.noimage { width: 256px; height: 160px; display: flex; align-items: center; justify-content: center; background: #eee; color: #888; }
table { border-collapse: collapse; flex: 1; min-width: 320px; } th { text-align: left; padding: 0.25em 1em 0.25em 0; color: #555; font-weight: 500; vertical-align: top; white-space: nowrap; }
td { padding: 0.25em 0; } code { font-size: 0.9em; word-break: break-all; } .reason { color: #c62828; }
.plot { flex: 1 1 380px; max-width: 460px; } .plot svg { width: 100%; height: auto; } .noplot { color: #888; font-size: 0.9em; }
)";

}  // namespace

std::string reportJson(const Queue& queue, const std::vector<JobSummary>& jobs) {
    nlohmann::json list = nlohmann::json::array();
    for (const JobSummary& s : jobs) list.push_back(jobJson(s));
    return nlohmann::json({{"queue", queue.file}, {"output_dir", queue.outputDir}, {"generated", localTimeNow()}, {"jobs", list}})
               .dump(2, ' ', false, nlohmann::json::error_handler_t::replace) +
           "\n";
}

std::string reportHtml(const Queue& queue, const std::vector<JobSummary>& jobs) {
    std::map<std::string, int> counts;
    for (const JobSummary& s : jobs) ++counts[verdict(s)];
    std::string html = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>spbpm report: " +
                       escape(fileName(queue.file)) + "</title><style>" + kStyle + "</style></head><body>\n";
    html += "<h1>Render report</h1><p class=\"meta\">queue <code>" + escape(queue.file) + "</code>, written " +
            localTimeNow() + "</p><p class=\"summary\">";
    for (const auto& [verdictName, n] : counts) html += "<span class=\"" + verdictName + "\">" + std::to_string(n) + " " + verdictName + "</span>";
    html += "</p>\n";
    for (const JobSummary& s : jobs) html += jobCard(s);
    return html + "</body></html>\n";
}

void writeReport(const Queue& queue, const std::vector<JobSummary>& jobs) {
    const std::filesystem::path dir(queue.outputDir);
    for (const auto& [name, text] : {std::pair{"report.json", reportJson(queue, jobs)}, std::pair{"report.html", reportHtml(queue, jobs)}}) {
        writeTextFileAtomically((dir / name).string(), text);
    }
}

}  // namespace spbpm
