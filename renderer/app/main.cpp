// The spbpm command: `render` a scene to OUT.exr, OUT.png and OUT.json, or
// `compare` two images with the accuracy metric.
#include <CLI/CLI.hpp>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <cstdio>
#include <map>
#include <sstream>
#include "integrators/render_loop.h"
#include "jobs/batch.h"
#include "core/build_info.h"
#include "core/scene_node.h"
#include "film/accuracy.h"
#include "output/cost_curve.h"
#include "output/atomic_file.h"
#include "output/exr.h"
#include "output/live_preview.h"
#include "output/progress_line.h"
#include "output/provenance.h"
#include "output/render_outputs.h"
#include "scene/effect_analysis.h"
#include "scene/scene.h"

namespace spbpm {
namespace {

/// The options of `render` and `cost` that set a render setting: each is the
/// key of a settings layer applied over the scene's `render:` block, read and
/// validated by the settings themselves, as a queue's layers are
/// (integrators/render_settings.h). --effects takes the list comma-separated.
struct SettingOption {
    const char* flag;
    const char* key;
    const char* value;  // what --help calls the value
    const char* help;
};
constexpr SettingOption kSettingOptions[] = {
    {"--time-limit", "time_limit", "S", "Seconds; stop then whatever the accuracy"},
    {"--accuracy", "accuracy", "A", "Stop once the estimated relative error is at or below this"},
    {"--iterations", "iterations", "N", "Stop after this many iterations"},
    {"--threads", "threads", "N", "Threads (0 = every core)"},
    {"--method", "method", "M", "Parallelization: sync | async | semisync"},
    {"--groups", "groups", "K", "semisync: synchronous groups (0 = one per thread)"},
    {"--map-sharing", "map_sharing", "S", "semisync: paper | overlapped (maps stay open through the next backward paths)"},
    {"--photon-budget", "photon_budget", "N", "Most backward photons held at once, all maps together (0 = one per pixel)"},
    {"--integrator", "integrator", "I", "spbpm (default) | spbpm-mis (SPBPM and paths under MIS) | pt (plain path tracer)"},
    {"--seed", "seed", "N", "Random seed"},
    {"--sampler", "sampler", "S", "independent (default) | stratified (each pixel's camera paths stratified)"},
    {"--max-depth", "max_depth", "N", "Longest path, in segments"},
    {"--effects", "effects", "LIST", "Only these light components, comma-separated: direct, indirect, caustics, volume"},
};

struct RenderOptions {
    std::string scene, output;
    std::map<std::string, std::optional<std::string>> settings;  // by key: the values given
    std::string reference;
    std::vector<std::string> defines;  // NAME=VALUE, for an XML scene's $NAMEs
    bool quiet = false;
    std::string progress = "line";  // line (on a terminal) | json (on stdout) | none
    double previewInterval = 0;     // seconds between live previews; 0: none
    bool printSettings = false;  // print the effective settings and render nothing
    std::string replay;          // render again what this OUT.json's provenance says
};

/// -D NAME=VALUE, as `mitsuba -D`.
SceneDefines definesOf(const RenderOptions& o) {
    SceneDefines defines;
    for (const std::string& d : o.defines) {
        const auto eq = d.find('=');
        if (eq == std::string::npos || eq == 0) throw std::runtime_error("-D '" + d + "': expected NAME=VALUE");
        defines[d.substr(0, eq)] = d.substr(eq + 1);
    }
    return defines;
}

/// The settings given on the command line as one settings layer; its errors
/// read "command line: KEY: ...".
SceneNode commandLineLayer(const RenderOptions& o) {
    const SourcePosition here{std::make_shared<const std::string>("command line")};
    SceneValue layer = SceneValue::map(here);
    for (const auto& [key, value] : o.settings) {
        if (!value) continue;
        if (key != "effects") {
            layer.add(key, SceneValue::scalar(*value, here));
            continue;
        }
        SceneValue& list = layer.add(key, SceneValue::list(here));
        std::stringstream names(*value);
        for (std::string name; std::getline(names, name, ',');) list.items.push_back(SceneValue::scalar(name, here));
    }
    return SceneNode(std::move(layer));
}

/// The progress line, redrawn in place on a terminal.
void showProgress(const RenderStats& s, std::optional<double> target) {
    std::fprintf(stderr, "\r%s   ", progressLine(s, target).c_str());
    std::fflush(stderr);
}

/// `--progress json`: one object a line on stdout, for farm tools.
void printProgressJson(const RenderStats& s, std::optional<double> target, bool stopped) {  // the last: stopped
    std::printf("%s\n", progressJson(s, target, stopped).c_str());
    std::fflush(stdout);
}

struct RenderResult {
    RenderStats stats;
    std::optional<double> target;  // the accuracy asked for
};

/// The scene a render reads and the settings it renders with: the scene
/// file's, then (with --replay) the record's, then the command line's.
struct SceneToRender {
    std::string path;
    SceneDefines defines;
    std::unique_ptr<Scene> scene;
    RenderSettings settings;
};

SceneToRender sceneToRender(const RenderOptions& o) {
    if (o.replay.empty() == o.scene.empty()) throw std::runtime_error("render: give a scene file or --replay OUT.json, one of them");
    if (!o.replay.empty() && !o.defines.empty()) throw std::runtime_error("--replay: the record's defines are the render's: no -D");
    SceneToRender s;
    std::optional<Replay> replay;
    if (!o.replay.empty()) replay = readReplay(o.replay);
    s.path = replay ? replay->scene : o.scene;
    s.defines = replay ? replay->defines : definesOf(o);
    s.scene = Scene::load(s.path, s.defines);
    s.settings = RenderSettings::ofScene(*s.scene);
    if (replay) s.settings.read(replay->settings);
    s.settings.read(commandLineLayer(o));
    return s;
}

/// Renders as `spbpm render` does and writes OUT.exr, OUT.png and OUT.json.
RenderResult renderScene(const RenderOptions& o) {
    if (o.output.empty()) throw std::runtime_error("render: -o,--output is required");
    prepareOutputFolder(o.output);
    const std::string started = utcNow();
    SceneToRender toRender = sceneToRender(o);
    const std::unique_ptr<Scene>& scene = toRender.scene;
    const RenderSettings& settings = toRender.settings;
    const Provenance provenance = provenanceOf(*scene, toRender.path, toRender.defines, settings, started);

    if (!o.quiet) std::fprintf(stderr, "%s\n", describeEffects(analyzeEffects(*scene), settings.effects).c_str());
    FilmAccumulator film = makeFilm(*scene, settings);
    const bool json = o.progress == "json" && !o.quiet;
    const bool terminal = o.progress == "line" && !o.quiet && isatty(STDERR_FILENO);
    std::optional<FloatImage> reference;
    if (!o.reference.empty()) reference = readExr(o.reference);
    if (reference && (reference->width != scene->film.width || reference->height != scene->film.height))
        throw std::runtime_error("--reference '" + o.reference + "' is " + std::to_string(reference->width) + "x" +
                                 std::to_string(reference->height) + ", the film " + std::to_string(scene->film.width) +
                                 "x" + std::to_string(scene->film.height));
    LivePreview preview(o.output, o.previewInterval, provenance, 0,
                        [](const std::string& warning) { std::fprintf(stderr, "\nspbpm: warning: %s\n", warning.c_str()); });
    RenderHooks hooks;
    if (terminal) hooks.progress = [&](const RenderStats& s) { showProgress(s, settings.accuracy); };
    if (json) hooks.progress = [&](const RenderStats& s) { printProgressJson(s, settings.accuracy, !s.stopReason.empty()); };
    if (preview.enabled()) hooks.phaseDone = [&](const RenderStats& s, const FilmAccumulator& f) { preview.phaseDone(s, f); };
    hooks.reference = reference ? &*reference : nullptr;
    RenderStats stats = renderProgressively(*scene, settings, film, hooks);
    if (terminal) std::fprintf(stderr, "\n");

    writeRenderOutputs(o.output, film, stats, provenance);
    if (preview.enabled()) removePreview(o.output);
    if (stats.counts.rejectedSamples > 0)
        std::fprintf(stderr, "spbpm: %llu samples were NaN or infinite and were left out\n",
                     (unsigned long long)stats.counts.rejectedSamples);
    return {stats, settings.accuracy};
}

/// `spbpm render --settings`: the settings the render would use, after every
/// layer, as JSON; nothing is rendered or written.
int printEffectiveSettings(const RenderOptions& o) {
    std::printf("%s\n", settingsJson(sceneToRender(o).settings, 2).c_str());
    return 0;
}

int runRender(const RenderOptions& o) {
    if (o.printSettings) return printEffectiveSettings(o);
    renderScene(o);
    return 0;
}

/// `spbpm cost`: renders, fits the error against time, prints what each
/// accuracy took (measured) or would take (extrapolated), and plots the curve
/// to OUT.cost.svg.
int runCost(const RenderOptions& o) {
    const RenderResult r = renderScene(o);
    const auto curve = fitCostCurve(r.stats.history);
    const auto table = costTable(r.stats.history, curve, {0.10, 0.05, 0.02, 0.01, 0.005});
    if (curve) std::printf("fit: error = %.4g * t^-%.3f (t in seconds)\n", curve->c, curve->b);
    else std::printf("fit: not enough history for a fit (render longer)\n");
    std::printf("%-9s %12s\n", "accuracy", "seconds");
    for (const CostRow& row : table) {
        if (!row.known) std::printf("%8.1f%% %12s\n", 100 * row.accuracy, "-");
        else std::printf("%8.1f%% %12.1f%s\n", 100 * row.accuracy, row.seconds, row.measured ? "" : "  (from the fit)");
    }
    const std::string plot = withExtension(o.output, ".cost.svg"), svg = costPlotSvg(r.stats.history, curve, table, r.target);
    writeTextFileAtomically(plot, svg);
    std::printf("plot: %s\n", plot.c_str());
    return 0;
}

int runCompare(const std::string& a, const std::string& reference) {
    FloatImage img = readExr(a), ref = readExr(reference);
    double error = relativeRmsError(img, ref);
    double meanRatio = meanLuminance(img) / meanLuminance(ref);
    std::printf("relative_rms_error %.6f\nmean_luminance_ratio %.6f\n", error, meanRatio);
    return 0;
}

}  // namespace
}  // namespace spbpm

int main(int argc, char** argv) {
    using namespace spbpm;
    CLI::App app{"spbpm: stochastic progressive backward photon mapping"};
    app.require_subcommand(1);

    RenderOptions r;
    CLI::App* render = app.add_subcommand("render", "Render a scene to OUT.exr, OUT.png and OUT.json");
    CLI::App* cost = app.add_subcommand("cost", "Render, then tabulate and plot what each accuracy costs in time");
    for (CLI::App* cmd : {render, cost}) {
        cmd->add_option("scene", r.scene, "Scene file: YAML, or Mitsuba 3 XML (.xml)");
        cmd->add_option("-D,--define", r.defines, "NAME=VALUE: an XML scene's $NAME, over its <default>");
        cmd->add_option("-o,--output", r.output, "Output EXR path (required, but with --settings)");
        for (const SettingOption& option : kSettingOptions)
            cmd->add_option(option.flag, r.settings[option.key], option.help)->type_name(option.value);
        cmd->add_option("--reference", r.reference,
                           "A reference EXR: the history then records the true error against it too");
        cmd->add_flag("-q,--quiet", r.quiet, "No progress line");
        cmd->add_option("--progress", r.progress,
                        "line: a progress line on stderr, on a terminal (default); json: one JSON object a line on "
                        "stdout (seconds, iterations, estimated_error, target, seconds_left, rays, stop_reason); none")
            ->check(CLI::IsMember({"line", "json", "none"}));
        cmd->add_option("--preview-interval", r.previewInterval,
                        "Seconds between live previews OUT.preview.exr and .png while rendering (default 0: none)")
            ->check(CLI::Range(0.0, 86400.0));
    }
    render->add_flag("--settings", r.printSettings,
                     "Print the settings the render would use (scene, then command line) as JSON; render nothing");
    render->add_option("--replay", r.replay,
                       "Render again what OUT.json's provenance says: its scene and settings, once every file's SHA-256 matches");
    cost->get_option("scene")->required();
    cost->get_option("--output")->required();
    app.set_version_flag("--version", std::string("spbpm ") + spbpmVersion() + " (commit " + spbpmCommit() + ")",
                         "Print the version and the commit it was built from");

    std::string queueFile;
    BatchOptions batchOptions;
    CLI::App* batch = app.add_subcommand("batch", "Render a queue of scenes, each to its target, resumably; see docs/scene-format.md");
    batch->add_option("queue", queueFile, "Queue file (YAML)");
    batch->add_flag("--dry-run", batchOptions.dryRun, "Show the plan and predicted times; render nothing");
    batch->add_flag("--check", batchOptions.check, "Compare each job that names a reference with it; fail on a regression");
    batch->add_option("--junit", batchOptions.junit, "Also write a JUnit XML report of the jobs to FILE, for CI")->type_name("FILE");
    batch->add_flag("--rerun", batchOptions.rerun,
                    "Render every job again from its first iteration (a regression run of a new build; the trend keeps each run)");
    CLI::App* batchStatus = batch->add_subcommand("status", "A table of the queue's jobs: state, accuracy, time used and left");
    CLI::App* batchCancel = batch->add_subcommand("cancel", "Slurm: cancel the queue's jobs (running tasks checkpoint first)");
    CLI::App* batchUpdate = batch->add_subcommand(
        "update-references", "Make the renders of the jobs that pass (done, at their target, agreeing with their reference) their references");
    bool acceptRegressions = false;
    batchUpdate->add_flag("--accept-regressions", acceptRegressions,
                          "Also promote renders that disagree with their reference (a change meant to alter the images)");
    // What the Slurm batch scripts run on the nodes (not for people: hidden).
    std::string jobName;
    int64_t taskIndex = 0;
    CLI::App* batchTask = batch->add_subcommand("task", "Slurm: render one task of a job (run by the batch scripts)")->group("");
    CLI::App* batchMerge = batch->add_subcommand("merge", "Slurm: merge a split job's tasks (run by the batch scripts)")->group("");
    for (CLI::App* cmd : {batchTask, batchMerge}) cmd->add_option("--job", jobName, "The job's name")->required();
    batchTask->add_option("--task", taskIndex, "The split job's task index (SLURM_ARRAY_TASK_ID)")->check(CLI::NonNegativeNumber);
    for (CLI::App* cmd : {batchStatus, batchCancel, batchUpdate, batchTask, batchMerge})
        cmd->add_option("queue", queueFile, "Queue file (YAML)")->required();
    for (CLI::App* cmd : {batch, batchStatus, batchCancel, batchUpdate, batchTask, batchMerge}) {
        cmd->add_option("--output-dir", batchOptions.outputDir, "Instead of the queue's output_dir");
        cmd->add_option("--backend", batchOptions.backend, "Instead of the queue's backend: local (default) | slurm")
            ->check(CLI::IsMember({"local", "slurm"}));
    }

    std::string image, reference;
    CLI::App* compare = app.add_subcommand("compare", "Accuracy metric of an image against a reference");
    compare->add_option("image", image)->required();
    compare->add_option("reference", reference)->required();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --help
        std::fprintf(stderr, "spbpm: %s\n", e.what());   // one line, as for every other error
        return 2;
    }
    try {
        if (*render) return runRender(r);
        if (*cost) return runCost(r);
        if (*batchStatus) return printBatchStatus(queueFile, batchOptions);
        if (*batchCancel) return cancelBatch(queueFile, batchOptions);
        if (*batchUpdate) return updateReferences(queueFile, batchOptions, acceptRegressions);
        if (*batchTask) return runBatchTask(queueFile, batchOptions, jobName, taskIndex);
        if (*batchMerge) return runBatchMerge(queueFile, batchOptions, jobName);
        if (*batch) {
            if (queueFile.empty()) throw std::runtime_error("batch: a queue file is required");
            return runBatch(queueFile, batchOptions);
        }
        return runCompare(image, reference);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm: %s\n", e.what());
        return 1;
    }
}
