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
#include "jobs/report_pictures.h"
#include "jobs/trend.h"
#include "output/render_outputs.h"

namespace spbpm {

namespace {


std::string verdict(const JobSummary& s) { return verdictOf(s.record); }

bool exists(const std::string& path) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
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
    if (previewShown(r) && exists(s.files.preview)) j["preview"] = fileName(s.files.preview);
    if (r.check) j["check"] = checkJson(*r.check);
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

/// The finished job's pictures (made once, kept beside its checkpoint).
std::optional<JobPictures> picturesOf(const Queue& queue, const JobSummary& s) {
    if (s.record.state != JobState::Done || !s.job->outputs.exr || !exists(s.files.exr)) return std::nullopt;
    const std::string cache = (std::filesystem::path(JobFiles::stateFolder(queue)) / (s.job->name + ".pictures.json")).string();
    return jobPictures(s.files.exr, s.job->reference, cache);
}

std::string image(const std::string& src, const std::string& alt, const std::string& link) {
    return "<a href=\"" + escape(link) + "\"><img alt=\"" + escape(alt) + "\" src=\"" + escape(src) + "\"></a>";
}

/// The render's thumbnail (embedded), or the live preview of a job not done
/// (linked: the file is rewritten while the job runs).
std::string thumbnail(const Queue& queue, const JobSummary& s, const std::optional<JobPictures>& pictures) {
    const std::string previewPng = withExtension(s.files.preview, ".png");
    const bool previewComing = s.record.state == JobState::Running && queue.previewInterval > 0;
    const std::string full = fileName(s.job->outputs.png ? s.files.png : s.files.exr);
    if (pictures && !pictures->thumbnail.empty()) return image(pictures->thumbnail, s.job->name, full);
    if (s.record.state == JobState::Done && s.job->outputs.png && exists(s.files.png))
        return image(fileName(s.files.png), s.job->name, fileName(s.files.png));
    if (previewShown(s.record) && (exists(previewPng) || previewComing))
        return image(fileName(previewPng), s.job->name + " (live preview)", fileName(previewPng)) +
               "<div class=\"caption\">live preview (<a href=\"" + escape(fileName(s.files.preview)) +
               "\">EXR</a>), rewritten while it renders: reload to update</div>";
    return "<div class=\"noimage\">no image yet</div>";
}

std::string figure(const std::string& src, const std::string& caption) {
    return "<figure><img alt=\"" + escape(caption) + "\" src=\"" + src + "\"><figcaption>" + caption + "</figcaption></figure>";
}

/// Render, reference, difference and error map side by side, with the verdict.
std::string comparison(const JobSummary& s, const std::optional<JobPictures>& pictures) {
    if (s.job->reference.empty() || !pictures) return "";
    std::string html = "<div class=\"comparison\"><h3>Against the reference <code>" + escape(s.job->reference) + "</code></h3>";
    const JobRecord& r = s.record;
    const std::string verdictText = !r.check ? "not checked (run the batch with --check)"
                                    : (r.check->passed() ? "agrees: " : "<b>regression</b>: ") + escape(checkText(*r.check));
    html += "<p class=\"verdict\">" + verdictText + "</p>";
    if (!pictures->comparison) return html + "<p class=\"reason\">no pictures: " + escape(pictures->problem) + "</p></div>";
    const ComparisonPictures& c = *pictures->comparison;
    char gain[32];
    std::snprintf(gain, sizeof gain, "%g", kDifferenceGain);
    html += "<div class=\"pictures\">" + figure(c.render, "render") + figure(c.reference, "reference") +
            figure(c.difference, std::string("|render &minus; reference| &times; ") + gain);
    if (c.errorMap.empty()) return html + "</div><p class=\"noplot\">No error map: the render has no error.Y yet.</p></div>";
    char share[160];
    std::snprintf(share, sizeof share, "%.2f %% of the pixels beyond &plusmn;3 (Gaussian noise: 0.27 %%)", 100 * c.shareBeyond3);
    const std::string units = c.referenceHasError ? "both images' error.Y" : "the render's error.Y; the reference has none";
    html += figure(c.errorMap, "error in expected errors (" + units + ")") + "</div>";
    char range[16];
    std::snprintf(range, sizeof range, "%g", kErrorMapRange);
    html += "<div class=\"legend\"><span>&minus;" + std::string(range) + " darker</span><span class=\"scale\" style=\"background: " +
            errorMapGradientCss() + "\"></span><span>+" + range + " brighter</span> <span class=\"share\">" + share + "</span></div>";
    return html + "</div>";
}

std::string jobCard(const Queue& queue, const JobSummary& s, const std::vector<TrendPoint>& trend) {
    const JobRecord& r = s.record;
    const std::string v = verdict(s);
    const std::optional<JobPictures> pictures = picturesOf(queue, s);
    std::string html = "<section class=\"job " + v + "\"><h2>" + escape(s.job->name) + " <span class=\"badge\">" + v + "</span></h2>";
    html += "<div class=\"body\"><div class=\"thumb\">" + thumbnail(queue, s, pictures) + "</div><table>";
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
    if (r.check) html += row("check", escape(checkText(*r.check)) + (r.check->passed() ? ": ok" : ": <b>regression</b>"));
    if (r.state == JobState::Done) {
        std::string links;
        if (s.job->outputs.exr) links += "<a href=\"" + escape(fileName(s.files.exr)) + "\">EXR</a> ";
        links += "<a href=\"" + escape(fileName(s.files.json)) + "\">JSON</a> <a href=\"" + escape(fileName(s.files.log)) + "\">log</a>";
        html += row("files", links);
    }
    html += "</table><div class=\"plot\">" + convergencePlot(s) + "</div></div>";
    html += comparison(s, pictures);
    if (const std::string svg = trendSvg(trend); !svg.empty())
        html += "<div class=\"trend\"><h3>Over the last " + std::to_string(std::min(trend.size(), kTrendRuns)) + " runs</h3>" + svg + "</div>";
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
.caption { color: #666; font-size: 0.85em; margin-top: 0.3em; }
.comparison h3, .trend h3 { font-size: 1em; margin: 1em 0 0.3em; color: #444; } .verdict { margin: 0.2em 0 0.6em; }
.pictures { display: flex; gap: 0.8em; flex-wrap: wrap; } figure { margin: 0; } figcaption { font-size: 0.8em; color: #555; max-width: 240px; }
.pictures img { width: 240px; height: auto; display: block; border: 1px solid #ccc; image-rendering: pixelated; }
.legend { display: flex; align-items: center; gap: 0.5em; font-size: 0.8em; color: #555; margin-top: 0.4em; }
.legend .scale { display: inline-block; width: 200px; height: 12px; border: 1px solid #ccc; } .legend .share { margin-left: 1em; }
.trend svg { margin-right: 1em; }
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
    const auto trend = readTrend(queue);
    for (const JobSummary& s : jobs) {
        const auto points = trend.find(s.job->name);
        html += jobCard(queue, s, points == trend.end() ? std::vector<TrendPoint>{} : points->second);
    }
    return html + "</body></html>\n";
}

void writeReport(const Queue& queue, const std::vector<JobSummary>& jobs) {
    const std::filesystem::path dir(queue.outputDir);
    for (const auto& [name, text] : {std::pair{"report.json", reportJson(queue, jobs)}, std::pair{"report.html", reportHtml(queue, jobs)}}) {
        writeTextFileAtomically((dir / name).string(), text);
    }
}

}  // namespace spbpm
