#include "jobs/junit_report.h"
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <pugixml.hpp>
#include <sstream>
#include "core/build_info.h"
#include "output/atomic_file.h"
#include "output/progress_line.h"
#include "output/provenance.h"

namespace spbpm {

namespace {

/// Each of the testcase's possible outcomes but a pass.
struct Outcome {
    const char* element;  // failure | error | skipped; nullptr: passed
    std::string type, message;
};

Outcome outcomeOf(const JobSummary& s, bool checked) {
    JobRecord r = s.record;
    if (!checked) r.check.reset();
    const std::string verdict = verdictOf(r);
    if (r.state == JobState::Failed) return {"error", "failed", r.reason};
    if (r.state != JobState::Done)
        return {"skipped", verdict, verdict + (r.state == JobState::Pending ? ": not rendered yet" : ": resumes on the next run")};
    if (verdict == "regression") return {"failure", verdict, checkText(*r.check)};
    if (verdict == "short")
        return {"failure", verdict, "stopped short of its accuracy target: error " + percentText(r.estimatedError) + " for " +
                                        percentText(r.target.value_or(0)) + " (" + r.stopReason + ")"};
    return {nullptr, "", ""};
}

/// What the job's render did, for the testcase's output.
std::string details(const JobSummary& s) {
    const JobRecord& r = s.record;
    std::ostringstream text;
    text << "scene: " << s.job->scene << "\n";
    if (r.state == JobState::Done)
        text << "estimated error " << percentText(r.estimatedError) << " in " << r.seconds << " s, " << r.iterations
             << " iterations (" << r.stopReason << ")\n";
    if (r.check) text << "check: " << checkText(*r.check) << "\n";
    if (r.state == JobState::Done) text << "output: " << s.files.exr << "\n";
    return text.str();
}

/// Seconds as JUnit's `time` attributes give them, to the millisecond.
std::string secondsText(double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", seconds);
    return text;
}

}  // namespace

std::string junitXml(const Queue& queue, const std::vector<JobSummary>& jobs, bool checked) {
    pugi::xml_document doc;
    pugi::xml_node decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    const std::string suiteName = std::filesystem::path(queue.file).stem().string();
    pugi::xml_node suites = doc.append_child("testsuites");
    suites.append_attribute("name") = "spbpm batch";
    pugi::xml_node suite = suites.append_child("testsuite");
    suite.append_attribute("name") = suiteName.c_str();
    suite.append_attribute("timestamp") = localTimeNow().c_str();
    suite.append_attribute("hostname") = hostName().c_str();
    pugi::xml_node properties = suite.append_child("properties");
    for (const auto& [name, value] : {std::pair<std::string, std::string>{"queue", queue.file}, {"output_dir", queue.outputDir},
                                      {"spbpm_version", spbpmVersion()}, {"spbpm_commit", spbpmCommit()}}) {
        pugi::xml_node property = properties.append_child("property");
        property.append_attribute("name") = name.c_str();
        property.append_attribute("value") = value.c_str();
    }
    int failures = 0, errors = 0, skipped = 0;
    double seconds = 0;
    for (const JobSummary& s : jobs) {
        pugi::xml_node testcase = suite.append_child("testcase");
        testcase.append_attribute("name") = s.job->name.c_str();
        testcase.append_attribute("classname") = ("spbpm." + suiteName).c_str();
        const double time = s.record.state == JobState::Done ? s.record.seconds : 0;
        testcase.append_attribute("time") = secondsText(time).c_str();
        seconds += time;
        const Outcome outcome = outcomeOf(s, checked);
        if (outcome.element) {
            pugi::xml_node result = testcase.append_child(outcome.element);
            result.append_attribute("type") = outcome.type.c_str();
            result.append_attribute("message") = outcome.message.c_str();
            const std::string e = outcome.element;
            failures += e == "failure";
            errors += e == "error";
            skipped += e == "skipped";
        }
        testcase.append_child("system-out").text() = details(s).c_str();
    }
    for (pugi::xml_node node : {suites, suite}) {
        node.append_attribute("tests") = int(jobs.size());
        node.append_attribute("failures") = failures;
        node.append_attribute("errors") = errors;
        node.append_attribute("skipped") = skipped;
        node.append_attribute("time") = secondsText(seconds).c_str();
    }
    std::ostringstream out;
    doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
    return out.str();
}

void writeJunitReport(const std::string& path, const Queue& queue, const std::vector<JobSummary>& jobs, bool checked) {
    writeTextFileAtomically(path, junitXml(queue, jobs, checked));
}

}  // namespace spbpm
