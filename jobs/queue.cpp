#include "jobs/queue.h"
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include "core/hash.h"
#include "output/atomic_file.h"

namespace spbpm {

namespace {

/// Paths as absolute ones: a job's record names its scene the same from any
/// folder, and so do the Slurm scripts that nodes start elsewhere.
std::string absolute(const std::string& path) { return std::filesystem::absolute(path).lexically_normal().string(); }

/// A job's name becomes its file names: letters, digits, '.', '_' and '-' only.
void checkName(const SceneNode& entry, const std::string& name) {
    const bool ok = !name.empty() && name[0] != '.' && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    });
    if (!ok) entry.failAt("name", "must be letters, digits, '.', '_' or '-' (it names the output files), got '" + name + "'");
    std::string lower = name;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (lower == "journal" || lower == "report")
        entry.failAt("name", "'" + name + "' would overwrite the batch's own " + lower + ".json");
}

OutputSet readOutputs(const SceneNode& node, OutputSet outputs) {
    auto list = node.optionalChild("outputs");
    if (!list) return outputs;
    if (!list->isSequence()) list->fail("must be a list of exr and png");
    outputs = {false, false};
    for (const SceneNode& item : list->elements()) {
        const std::string kind = item.asString();
        if (kind == "exr") outputs.exr = true;
        else if (kind == "png") outputs.png = true;
        else item.fail("must be exr or png (NAME.json is always written), got '" + kind + "'");
    }
    return outputs;
}

/// `defines:`, NAME: VALUE for a Mitsuba XML scene's $NAMEs (as -D), over those it has.
void readDefines(const SceneNode& node, SceneDefines& defines) {
    auto d = node.optionalChild("defines");
    if (!d) return;
    if (!d->isMap()) d->fail("must be a mapping of NAME: VALUE, for a Mitsuba XML scene's $NAMEs");
    for (const auto& [name, value] : d->entries()) defines[name] = value.asString();
}

/// The keys a job and the defaults share besides the render settings.
void readJobOptions(const SceneNode& node, Job& job) {
    job.priority = node.getInt("priority", job.priority, -1000000, 1000000);
    job.retries = node.getInt("retries", job.retries, 0, 100);
    job.split = node.getInt("split", job.split, 1, 4096);
    job.outputs = readOutputs(node, job.outputs);
    readDefines(node, job.defines);
}

/// The `slurm:` block. A wall time is checked against sbatch's formats now:
/// minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS.
SlurmOptions readSlurmOptions(const SceneNode& node) {
    SlurmOptions o;
    if (!node.isMap()) node.fail("must be a mapping of partition, account, time, cpus_per_task and extra_args");
    o.partition = node.getString("partition", "");
    o.account = node.getString("account", "");
    o.time = node.getString("time", "");
    static const std::regex wallTime(R"(^(\d+|\d+:\d{1,2}|\d+:\d{1,2}:\d{1,2}|\d+-\d+|\d+-\d+:\d{1,2}|\d+-\d+:\d{1,2}:\d{1,2})$)");
    if (!o.time.empty() && !std::regex_match(o.time, wallTime))
        node.failAt("time", "must be a Slurm wall time (minutes, HH:MM:SS or D-HH:MM:SS), got '" + o.time + "'");
    o.cpusPerTask = node.getInt("cpus_per_task", 0, 1, 100000);
    if (auto extra = node.optionalChild("extra_args")) {
        if (!extra->isSequence()) extra->fail("must be a list of sbatch arguments, such as [\"--qos=long\"]");
        for (const SceneNode& arg : extra->elements()) o.extraArgs.push_back(arg.asString());
    }
    node.finish();
    return o;
}

/// Checks the render settings of a layer now, so that a bad key fails the
/// whole queue at load time rather than its job in the night.
void validateSettings(const SceneNode& layer) {
    RenderSettings probe;
    probe.read(layer);
}

}  // namespace

RenderSettings Job::settingsOver(const RenderSettings& sceneSettings) const {
    RenderSettings s = sceneSettings;
    for (const SceneNode& layer : settingLayers) s.read(layer);
    return s;
}

std::string Job::specText() const {
    const auto scene = readFileText(this->scene);
    char hash[32];
    std::snprintf(hash, sizeof hash, "%016llx", (unsigned long long)(scene ? fnv1a(*scene) : 0));
    return "scene " + this->scene + " " + hash + "; outputs" + (outputs.exr ? " exr" : "") + (outputs.png ? " png" : "") +
           "; reference " + reference + (split > 1 ? "; split " + std::to_string(split) : "") + definesText() + "; " +
           settingsOver(RenderSettings{}).text();
}

std::string Job::definesText() const {
    std::string text;
    for (const auto& [name, value] : defines) text += (text.empty() ? "; defines " : " ") + name + "=" + value;
    return text;
}

Queue Queue::load(const std::string& path) {
    const SceneNode root = SceneNode::loadFile(path);
    Queue q;
    q.file = path;
    q.outputDir = absolute(root.resolvePath(root.getString("output_dir")));
    q.checkpointInterval = root.getNumberIn("checkpoint_interval", q.checkpointInterval, 1, 86400);
    q.previewInterval = root.getNumberIn("preview_interval", q.previewInterval, 0, 86400);
    q.backend = root.getString("backend", q.backend);
    if (q.backend != "local" && q.backend != "slurm")
        root.failAt("backend", "must be local or slurm, got '" + q.backend + "'");
    if (auto slurm = root.optionalChild("slurm")) q.slurm = readSlurmOptions(*slurm);

    Job defaults;
    std::optional<SceneNode> defaultsNode = root.optionalChild("defaults");
    if (defaultsNode) {
        if (!defaultsNode->isMap()) defaultsNode->fail("must be a mapping of render settings");
        readJobOptions(*defaultsNode, defaults);
        validateSettings(*defaultsNode);
    }
    const SceneNode jobs = root.child("jobs");
    if (!jobs.isSequence() || jobs.elements().empty()) jobs.fail("must be a list of at least one job");
    std::set<std::string> names;
    for (const SceneNode& entry : jobs.elements()) {
        if (!entry.isMap()) entry.fail("a job must be a mapping with at least name and scene");
        Job job = defaults;
        job.where = entry.location();
        job.name = entry.getString("name");
        checkName(entry, job.name);
        if (!names.insert(job.name).second) entry.failAt("name", "another job is already named '" + job.name + "'");
        job.scene = absolute(entry.resolvePath(entry.getString("scene")));
        if (entry.has("reference")) job.reference = absolute(entry.resolvePath(entry.getString("reference")));
        readJobOptions(entry, job);
        if (!job.defines.empty() && !isMitsubaScene(job.scene))
            (entry.has("defines") ? entry : *defaultsNode).failAt("defines", "defines fill a Mitsuba XML scene's $NAMEs; '" + job.scene + "' is YAML");
        if (!job.outputs.exr && !job.reference.empty())
            entry.failAt("outputs", "a job with a reference must write its EXR (the check reads it)");
        validateSettings(entry);
        if (defaultsNode) job.settingLayers.push_back(*defaultsNode);
        job.settingLayers.push_back(entry);
        q.jobs.push_back(std::move(job));
    }
    root.finish();
    std::stable_sort(q.jobs.begin(), q.jobs.end(), [](const Job& a, const Job& b) { return a.priority > b.priority; });
    return q;
}

const Job* Queue::find(const std::string& name) const {
    for (const Job& job : jobs)
        if (job.name == name) return &job;
    return nullptr;
}

}  // namespace spbpm
