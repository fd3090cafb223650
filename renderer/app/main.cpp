// The spbpm command: `render` a scene to OUT.exr, OUT.png and OUT.json, or
// `compare` two images with the accuracy metric.
#include <CLI/CLI.hpp>
#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include "integrators/render_loop.h"
#include "output/accuracy.h"
#include "output/exr.h"
#include "output/png.h"
#include "output/stats_json.h"
#include "scene/scene.h"

namespace spbpm {
namespace {

struct RenderOptions {
    std::string scene, output;
    std::optional<double> timeLimit, accuracy;
    std::optional<int64_t> iterations;
    std::optional<int> threads, groups, maxDepth;
    std::optional<std::string> method, integrator, mapSharing;
    std::optional<uint64_t> seed, photonBudget;
    std::string reference;
    bool quiet = false;
};

std::string ocioConfig() {
    const char* dir = std::getenv("SPBPM_CONFIG_DIR");
    return std::string(dir ? dir : SPBPM_CONFIG_DIR) + "/ocio/config.ocio";
}

std::string withExtension(const std::string& path, const std::string& ext) {
    return std::filesystem::path(path).replace_extension(ext).string();
}

std::string si(double v) {
    char buf[32];
    if (v >= 1e9) std::snprintf(buf, sizeof buf, "%.2fG", v / 1e9);
    else if (v >= 1e6) std::snprintf(buf, sizeof buf, "%.2fM", v / 1e6);
    else if (v >= 1e3) std::snprintf(buf, sizeof buf, "%.1fk", v / 1e3);
    else std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
}

/// The one-line progress display, redrawn in place on a terminal.
void showProgress(const RenderStats& s) {
    double t = std::max(s.seconds, 1e-9);
    char error[32] = "-";
    if (std::isfinite(s.estimatedError) && s.estimatedError > 0)
        std::snprintf(error, sizeof error, "%.2f%%", 100 * s.estimatedError);
    std::fprintf(stderr, "\r%s  it %lld  %.1fs  %s rays/s (%s fwd/s)  err %s   ", s.integrator.c_str(),
                 (long long)s.iterations, s.seconds, si(double(s.counts.totalRays()) / t).c_str(),
                 si(double(s.counts.forwardRays) / t).c_str(), error);
    std::fflush(stderr);
}

/// Makes the output's folder and checks it can be written to, before any time is
/// spent rendering: a render must not be lost to a typo in -o.
void prepareOutput(const std::string& output) {
    std::filesystem::path folder = std::filesystem::absolute(output).parent_path();
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);
    std::string probe = (folder / (".spbpm-write-test." + std::to_string(getpid()))).string();
    if (FILE* f = std::fopen(probe.c_str(), "w")) {
        std::fclose(f);
        std::remove(probe.c_str());
        return;
    }
    throw std::runtime_error("cannot write to the output folder '" + folder.string() + "'");
}

int runRender(const RenderOptions& o) {
    prepareOutput(o.output);
    auto scene = Scene::load(o.scene);
    RenderSettings settings = scene->settings;
    if (o.timeLimit) settings.timeLimit = *o.timeLimit;
    if (o.accuracy) settings.accuracy = *o.accuracy;
    if (o.iterations) settings.iterations = *o.iterations;
    if (o.threads) settings.threads = *o.threads;
    if (o.method) settings.method = *o.method;
    if (o.groups) settings.groups = *o.groups;
    if (o.mapSharing) settings.mapSharing = *o.mapSharing;
    if (o.photonBudget) settings.photonBudget = *o.photonBudget;
    if (o.integrator) settings.integrator = *o.integrator;
    if (o.seed) settings.seed = *o.seed;
    if (o.maxDepth) settings.maxDepth = *o.maxDepth;

    FilmAccumulator film = makeFilm(*scene, settings);
    bool terminal = !o.quiet && isatty(STDERR_FILENO);
    std::optional<FloatImage> reference;
    if (!o.reference.empty()) reference = readExr(o.reference);
    if (reference && (reference->width != scene->film.width || reference->height != scene->film.height))
        throw std::runtime_error("--reference '" + o.reference + "' is " + std::to_string(reference->width) + "x" +
                                 std::to_string(reference->height) + ", the film " + std::to_string(scene->film.width) +
                                 "x" + std::to_string(scene->film.height));
    RenderStats stats = renderProgressively(*scene, settings, film, terminal ? ProgressCallback(showProgress) : nullptr,
                                            reference ? &*reference : nullptr);
    if (terminal) std::fprintf(stderr, "\n");

    FloatImage image = film.image();
    std::vector<NamedChannel> layers;
    if (std::isfinite(stats.estimatedError)) layers.push_back({"error.Y", film.errorImage()});
    writeExr(o.output, image, layers);
    writePng(withExtension(o.output, ".png"), image, ocioConfig());
    writeStatsJson(withExtension(o.output, ".json"), stats, o.scene);
    if (stats.counts.rejectedSamples > 0)
        std::fprintf(stderr, "spbpm: %llu samples were NaN or infinite and were left out\n",
                     (unsigned long long)stats.counts.rejectedSamples);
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
    render->add_option("scene", r.scene, "Scene file (YAML)")->required();
    render->add_option("-o,--output", r.output, "Output EXR path")->required();
    render->add_option("--time-limit", r.timeLimit, "Seconds; stop then whatever the accuracy")
        ->check(CLI::Range(0.0, 1e9));
    render->add_option("--accuracy", r.accuracy, "Stop once the estimated relative error is at or below this")
        ->check(CLI::Range(1e-6, 10.0));
    render->add_option("--iterations", r.iterations, "Stop after this many iterations")->check(CLI::PositiveNumber);
    render->add_option("--threads", r.threads, "Threads (0 = every core)")->check(CLI::Range(0, 4096));
    render->add_option("--method", r.method, "Parallelization: sync | async | semisync")
        ->check(CLI::IsMember({"sync", "async", "semisync"}));
    render->add_option("--groups", r.groups, "semisync: synchronous groups (0 = one per thread)")
        ->check(CLI::Range(0, 1024));
    render->add_option("--map-sharing", r.mapSharing, "semisync: paper | overlapped (maps stay open through the next backward paths)")
        ->check(CLI::IsMember({"paper", "overlapped"}));
    render->add_option("--photon-budget", r.photonBudget,
                       "Most backward photons held at once, all maps together (0 = one per pixel)");
    render->add_option("--integrator", r.integrator, "spbpm (default) | pt (plain path tracer)")
        ->check(CLI::IsMember({"spbpm", "pt"}));
    render->add_option("--seed", r.seed, "Random seed");
    render->add_option("--max-depth", r.maxDepth, "Longest path, in segments")->check(CLI::Range(1, 65535));
    render->add_option("--reference", r.reference,
                       "A reference EXR: the history then records the true error against it too");
    render->add_flag("-q,--quiet", r.quiet, "No progress line");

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
        return runCompare(image, reference);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "spbpm: %s\n", e.what());
        return 1;
    }
}
