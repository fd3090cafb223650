// The batch runner end to end: `spbpm batch` is run as a process (as a user
// runs it), killed with SIGKILL or SIGTERM in the middle of a job, run out of
// disk, and started again; and the queue file's errors, read in-process.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <png.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include "jobs/queue.h"
#include "output/exr.h"
#include "temp_dir.h"

using namespace spbpm;
using spbpm::test::TempDir;
namespace fs = std::filesystem;

namespace {

using spbpm::test::readText;
using spbpm::test::writeText;

/// The project's Cornell box at size x size pixels, written into dir as NAME.yaml.
std::string writeCornellBox(const TempDir& dir, const std::string& name, int size) {
    std::string yaml = readText(std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-box/scene.yaml");
    yaml = std::regex_replace(yaml, std::regex("width: 256"), "width: " + std::to_string(size));
    yaml = std::regex_replace(yaml, std::regex("height: 256"), "height: " + std::to_string(size));
    const std::string path = dir.file(name + ".yaml");
    writeText(path, yaml);
    return path;
}

/// `spbpm ARGS...` started in a process group of its own (so that a kill of the
/// group is the power cut of the batch and its job together), its output to log.
struct SpbpmProcess {
    pid_t pid = -1;

    SpbpmProcess(const std::vector<std::string>& args, const std::string& log, rlim_t fileSizeLimit = RLIM_INFINITY) {
        std::vector<std::string> argv = {SPBPM_BINARY};
        argv.insert(argv.end(), args.begin(), args.end());
        std::vector<char*> cargs;
        for (std::string& a : argv) cargs.push_back(a.data());
        cargs.push_back(nullptr);
        pid = ::fork();
        if (pid == 0) {
            ::setpgid(0, 0);
            const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            ::dup2(fd, STDOUT_FILENO);
            ::dup2(fd, STDERR_FILENO);
            const rlimit limit{fileSizeLimit, fileSizeLimit};
            ::setrlimit(RLIMIT_FSIZE, &limit);
            ::execv(cargs[0], cargs.data());
            ::_exit(127);
        }
        ::setpgid(pid, pid);
    }
    /// The exit status, or 128 + the signal that ended it.
    int wait() {
        int status = 0;
        ::waitpid(pid, &status, 0);
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
};

int runSpbpm(const std::vector<std::string>& args, const std::string& log, rlim_t fileSizeLimit = RLIM_INFINITY) {
    return SpbpmProcess(args, log, fileSizeLimit).wait();
}

/// Waits (up to a minute) until condition holds.
void waitFor(const std::function<bool()>& condition, const std::string& what) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!condition()) {
        if (std::chrono::steady_clock::now() > deadline) FAIL("timed out waiting for " << what);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

nlohmann::json journalOf(const TempDir& dir) { return nlohmann::json::parse(readText(dir.file("out/journal.json"))); }

std::string stateOf(const TempDir& dir, const std::string& job) { return journalOf(dir)["jobs"][job]["state"]; }

/// Every file a finished job leaves, by name, with its bytes.
std::map<std::string, std::string> filesOf(const TempDir& dir, const std::string& job) {
    std::map<std::string, std::string> files;
    for (const char* ext : {".exr", ".png", ".json", ".log"}) files[job + ext] = readText(dir.file("out/" + job + ext));
    return files;
}

bool sameImage(const std::string& a, const std::string& b) {
    const FloatImage x = readExr(a), y = readExr(b);
    if (x.width != y.width || x.height != y.height) return false;
    for (size_t i = 0; i < x.pixels.size(); ++i)
        if (x.pixels[i].r != y.pixels[i].r || x.pixels[i].g != y.pixels[i].g || x.pixels[i].b != y.pixels[i].b) return false;
    return true;
}

std::string queueError(const std::string& text) {
    TempDir dir;
    writeText(dir.file("queue.yaml"), text);
    try {
        Queue::load(dir.file("queue.yaml"));
    } catch (const SceneError& e) {
        return std::regex_replace(e.what(), std::regex(".*queue\\.yaml"), "queue.yaml");
    }
    return "no error";
}

}  // namespace

TEST_CASE("A queue file's errors name the file, line, column and key", "[batch][queue]") {
    const std::string head = "output_dir: out\njobs:\n";
    CHECK(queueError("jobs: [{name: a, scene: s.yaml}]\n") == "queue.yaml:1:1: the key 'output_dir' is required");
    CHECK(queueError(head + "  - {name: a, scene: s.yaml, colour: red}\n") == "queue.yaml:3:30: jobs[0].colour: unknown key");
    CHECK(queueError(head + "  - {name: a}\n") == "queue.yaml:3:5: jobs[0]: the key 'scene' is required");
    CHECK(queueError(head + "  - {name: a, scene: s.yaml}\n  - {name: a, scene: t.yaml}\n") ==
          "queue.yaml:4:12: jobs[1].name: another job is already named 'a'");
    CHECK(queueError(head + "  - {name: ../a, scene: s.yaml}\n").find("jobs[0].name: must be letters") != std::string::npos);
    CHECK(queueError(head + "  - {name: a, scene: s.yaml, outputs: [exr, tiff]}\n") ==
          "queue.yaml:3:45: jobs[0].outputs[1]: must be exr or png (NAME.json is always written), got 'tiff'");
    CHECK(queueError("output_dir: out\ndefaults: {method: fastest}\njobs: [{name: a, scene: s.yaml}]\n") ==
          "queue.yaml:2:20: defaults.method: must be sync, async or semisync, got 'fastest'");
    CHECK(queueError(head + "  - {name: a, scene: s.yaml, accuracy: -1}\n").find("jobs[0].accuracy: must lie in") != std::string::npos);
    CHECK(queueError(head + "  - {name: a, scene: s.yaml, priority: high}\n").find("jobs[0].priority") != std::string::npos);
    CHECK(queueError("output_dir: out\njobs: []\n") == "queue.yaml:2:7: jobs: must be a list of at least one job");
    CHECK(queueError(head + "  - {name: Journal, scene: s.yaml}\n").find("would overwrite the batch's own journal.json") != std::string::npos);
    CHECK(queueError("output_dir: out\njobs: [{name: a, scene: s.yaml}\n").find("YAML syntax") != std::string::npos);
    // The Slurm backend's keys.
    CHECK(queueError("backend: pbs\n" + head + "  - {name: a, scene: s.yaml}\n") ==
          "queue.yaml:1:10: backend: must be local or slurm, got 'pbs'");
    CHECK(queueError("slurm: {time: 2h}\n" + head + "  - {name: a, scene: s.yaml}\n") ==
          "queue.yaml:1:15: slurm.time: must be a Slurm wall time (minutes, HH:MM:SS or D-HH:MM:SS), got '2h'");
    CHECK(queueError("slurm: {nodes: 4}\n" + head + "  - {name: a, scene: s.yaml}\n") == "queue.yaml:1:9: slurm.nodes: unknown key");
    CHECK(queueError("slurm: {extra_args: --qos=long}\n" + head + "  - {name: a, scene: s.yaml}\n")
              .find("slurm.extra_args: must be a list of sbatch arguments") != std::string::npos);
    CHECK(queueError(head + "  - {name: a, scene: s.yaml, split: 0}\n").find("jobs[0].split: must lie in") != std::string::npos);
}

TEST_CASE("A queue's Slurm settings: the backend, sbatch's options and split jobs", "[batch][queue]") {
    TempDir dir;
    writeText(dir.file("queue.yaml"), "output_dir: out\nbackend: slurm\n"
                                      "slurm: {partition: render, account: optics, time: \"1-12:00:00\", cpus_per_task: 32,\n"
                                      "        extra_args: [\"--qos=long\", \"--exclusive\"]}\n"
                                      "jobs:\n  - {name: a, scene: a.yaml, split: 8}\n  - {name: b, scene: a.yaml}\n");
    const Queue q = Queue::load(dir.file("queue.yaml"));
    CHECK(q.backend == "slurm");
    CHECK(q.slurm.partition == "render");
    CHECK(q.slurm.account == "optics");
    CHECK(q.slurm.time == "1-12:00:00");
    CHECK(q.slurm.cpusPerTask == 32);
    CHECK(q.slurm.extraArgs == std::vector<std::string>{"--qos=long", "--exclusive"});
    CHECK(q.jobs[0].split == 8);
    CHECK(q.jobs[1].split == 1);
    // Splitting changes which iterations each process traces: a finished job renders again.
    CHECK(q.jobs[0].specText() != q.jobs[1].specText());
}

TEST_CASE("A queue's Mitsuba XML jobs take defines, the job's over the defaults'", "[batch][queue]") {
    TempDir dir;
    writeText(dir.file("queue.yaml"), "output_dir: out\ndefaults: {defines: {res: 32, spp: 8}}\n"
                                      "jobs:\n  - {name: a, scene: a.xml, defines: {res: 16}}\n  - {name: b, scene: a.xml}\n");
    const Queue q = Queue::load(dir.file("queue.yaml"));
    CHECK(q.jobs[0].defines == SceneDefines{{"res", "16"}, {"spp", "8"}});
    CHECK(q.jobs[1].defines == SceneDefines{{"res", "32"}, {"spp", "8"}});
    CHECK(q.jobs[0].specText() != q.jobs[1].specText());  // other defines: another render
    CHECK(queueError("output_dir: out\njobs: [{name: a, scene: s.yaml, defines: {res: 16}}]\n")
              .find("jobs[0].defines: defines fill a Mitsuba XML scene's $NAMEs") != std::string::npos);
    CHECK(queueError("output_dir: out\njobs: [{name: a, scene: s.xml, defines: [res]}]\n").find("jobs[0].defines: must be a mapping") !=
          std::string::npos);
}

TEST_CASE("Queue jobs run by priority, then in file order, with defaults under their own settings", "[batch][queue]") {
    TempDir dir;
    writeText(dir.file("queue.yaml"), "output_dir: renders/tonight\n"
                                      "defaults: {accuracy: 0.02, time_limit: 3600, method: semisync, retries: 3}\n"
                                      "jobs:\n"
                                      "  - {name: a, scene: a.yaml}\n"
                                      "  - {name: b, scene: ../b.yaml, priority: 2, time_limit: 10, retries: 0}\n"
                                      "  - {name: c, scene: c.yaml, accuracy: 0.01, outputs: [exr]}\n");
    const Queue q = Queue::load(dir.file("queue.yaml"));
    REQUIRE(q.jobs.size() == 3);
    CHECK(q.jobs[0].name == "b");
    CHECK(q.jobs[1].name == "a");
    CHECK(q.jobs[2].name == "c");
    CHECK(q.outputDir == (dir.path / "renders/tonight").string());
    CHECK(q.jobs[0].scene == (dir.path.parent_path() / "b.yaml").string());
    RenderSettings fromScene;
    fromScene.threads = 1;
    const RenderSettings b = q.jobs[0].settingsOver(fromScene), c = q.jobs[2].settingsOver(fromScene);
    CHECK(b.timeLimit == 10);
    CHECK(*b.accuracy == 0.02);
    CHECK(b.threads == 1);
    CHECK(q.jobs[0].retries == 0);
    CHECK(q.jobs[1].retries == 3);
    CHECK(*c.accuracy == 0.01);
    CHECK(c.timeLimit == 3600);
    CHECK(q.jobs[2].outputs.exr);
    CHECK(!q.jobs[2].outputs.png);

    // What decides whether a finished job renders again: its settings, not its place in the queue.
    auto specOf = [&](const std::string& entry) {
        writeText(dir.file("q.yaml"), "output_dir: out\njobs: [" + entry + "]\n");
        return Queue::load(dir.file("q.yaml")).jobs[0].specText();
    };
    const std::string spec = specOf("{name: a, scene: a.yaml, accuracy: 0.02}");
    CHECK(specOf("{name: a, scene: a.yaml, accuracy: 0.02, priority: 5, retries: 0}") == spec);
    CHECK(specOf("{name: a, scene: a.yaml, accuracy: 0.01}") != spec);
    CHECK(specOf("{name: a, scene: a.yaml, accuracy: 0.02, outputs: [exr]}") != spec);
    writeText(dir.file("a.yaml"), "changed");
    CHECK(specOf("{name: a, scene: a.yaml, accuracy: 0.02}") != spec);  // the scene file's bytes count
}

TEST_CASE("A batch killed with SIGKILL in its second job resumes: the first job's files unchanged, the "
          "second at its target, the broken one failed with its reason",
          "[batch][slow]") {
    TempDir dir;
    writeCornellBox(dir, "small", 32);
    writeCornellBox(dir, "box", 64);
    writeText(dir.file("queue.yaml"), "output_dir: out\n"
                                      "checkpoint_interval: 1\n"
                                      "defaults: {time_limit: 120, method: semisync}\n"
                                      "jobs:\n"
                                      "  - {name: first, scene: small.yaml, iterations: 64}\n"
                                      "  - {name: second, scene: box.yaml, accuracy: 0.025}\n"
                                      "  - {name: broken, scene: missing.yaml}\n");
    const std::vector<std::string> args = {"batch", dir.file("queue.yaml")};
    SpbpmProcess batch(args, dir.file("run1.log"));
    waitFor([&] { return fs::exists(dir.file("out/.spbpm/second.checkpoint")); }, "the second job's first checkpoint");
    const auto firstFiles = filesOf(dir, "first");
    ::kill(-batch.pid, SIGKILL);  // the batch and its job's process at once, like a power cut
    CHECK(batch.wait() == 128 + SIGKILL);
    CHECK(stateOf(dir, "first") == "done");
    CHECK(stateOf(dir, "second") == "running");
    CHECK(!fs::exists(dir.file("out/second.exr")));

    CHECK(runSpbpm(args, dir.file("run2.log")) == 4);  // the broken job failed
    INFO(readText(dir.file("run2.log")));
    CHECK(filesOf(dir, "first") == firstFiles);
    const nlohmann::json journal = journalOf(dir);
    CHECK(journal["jobs"]["second"]["state"] == "done");
    CHECK(journal["jobs"]["second"]["stop_reason"] == "accuracy");
    CHECK(journal["jobs"]["second"]["estimated_error"].get<double>() <= 0.025);
    CHECK(journal["jobs"]["second"]["attempts"] == 2);
    CHECK(journal["jobs"]["broken"]["state"] == "failed");
    CHECK(journal["jobs"]["broken"]["reason"].get<std::string>().find("missing.yaml: cannot open the file") != std::string::npos);
    CHECK(readText(dir.file("out/second.log")).find("resuming from the checkpoint") != std::string::npos);
    const nlohmann::json report = nlohmann::json::parse(readText(dir.file("out/report.json")));
    REQUIRE(report["jobs"].size() == 3);
    CHECK(report["jobs"][1]["verdict"] == "met");
    CHECK(report["jobs"][2]["verdict"] == "failed");
}

TEST_CASE("A job stopped by SIGTERM checkpoints, and resumed ends with the image of an uninterrupted run", "[batch][slow]") {
    TempDir dir;
    writeCornellBox(dir, "box", 32);
    // sync and a fixed count of iterations: each iteration's random numbers and
    // radius depend on its index alone, so a resumed render is bit for bit the same.
    const std::string jobs = "defaults: {time_limit: 300, method: sync, iterations: 3000}\n"
                             "checkpoint_interval: 1\n"
                             "jobs: [{name: box, scene: box.yaml}]\n";
    writeText(dir.file("queue.yaml"), "output_dir: out\n" + jobs);
    writeText(dir.file("whole.yaml"), "output_dir: whole\n" + jobs);
    REQUIRE(runSpbpm({"batch", dir.file("whole.yaml")}, dir.file("whole.log")) == 0);

    SpbpmProcess batch({"batch", dir.file("queue.yaml")}, dir.file("run1.log"));
    waitFor([&] { return fs::exists(dir.file("out/.spbpm/box.checkpoint")); }, "the first checkpoint");
    ::kill(batch.pid, SIGTERM);
    CHECK(batch.wait() == 128 + SIGTERM);
    INFO(readText(dir.file("run1.log")));
    CHECK(stateOf(dir, "box") == "interrupted");
    CHECK(!fs::exists(dir.file("out/box.exr")));
    CHECK(readText(dir.file("out/box.log")).find("stopped by signal 15 after a checkpoint") != std::string::npos);

    CHECK(runSpbpm({"batch", dir.file("queue.yaml")}, dir.file("run2.log")) == 0);
    CHECK(stateOf(dir, "box") == "done");
    CHECK(sameImage(dir.file("out/box.exr"), dir.file("whole/box.exr")));
    // Done jobs are skipped; a changed entry renders again.
    const std::string before = readText(dir.file("out/box.exr"));
    CHECK(runSpbpm({"batch", dir.file("queue.yaml")}, dir.file("run3.log")) == 0);
    CHECK(readText(dir.file("run3.log")).find("done earlier") != std::string::npos);
    CHECK(readText(dir.file("out/box.exr")) == before);
}

/// The processes the batch has started (its jobs), from /proc.
std::vector<pid_t> childrenOf(pid_t pid) {
    std::istringstream in(readText("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children"));
    std::vector<pid_t> children;
    for (pid_t child; in >> child;) children.push_back(child);
    return children;
}

TEST_CASE("A job whose render crashes is retried, from its checkpoint", "[batch][slow]") {
    TempDir dir;
    writeCornellBox(dir, "box", 32);
    writeText(dir.file("queue.yaml"), "output_dir: out\ncheckpoint_interval: 1\n"
                                      "jobs: [{name: box, scene: box.yaml, method: sync, iterations: 3000}]\n");
    SpbpmProcess batch({"batch", dir.file("queue.yaml")}, dir.file("run.log"));
    waitFor([&] { return fs::exists(dir.file("out/.spbpm/box.checkpoint")); }, "the first checkpoint");
    const std::vector<pid_t> jobs = childrenOf(batch.pid);
    REQUIRE(jobs.size() == 1);
    ::kill(jobs[0], SIGSEGV);  // as if the render had dereferenced a bad pointer
    CHECK(batch.wait() == 0);
    const std::string out = readText(dir.file("run.log"));
    INFO(out);
    CHECK(out.find("the render crashed: Segmentation fault; trying again") != std::string::npos);
    CHECK(stateOf(dir, "box") == "done");
    CHECK(journalOf(dir)["jobs"]["box"]["attempts"] == 2);
    CHECK(readText(dir.file("out/box.log")).find("resuming from the checkpoint") != std::string::npos);
}

TEST_CASE("A full disk fails the job that cannot write, keeps what was finished, and the queue goes on", "[batch][slow]") {
    TempDir dir;
    writeCornellBox(dir, "small", 32);
    writeCornellBox(dir, "large", 512);
    writeText(dir.file("queue.yaml"), "output_dir: out\n"
                                      "defaults: {time_limit: 120, iterations: 4, retries: 1}\n"
                                      "jobs:\n"
                                      "  - {name: a, scene: small.yaml}\n"
                                      "  - {name: b, scene: large.yaml}\n"
                                      "  - {name: c, scene: small.yaml}\n");
    fs::create_directories(dir.file("out"));
    // A 1 MiB tmpfs where mounting is allowed (root); else a 1 MiB file-size
    // limit on the batch, which fails the same writes (EFBIG for ENOSPC).
    const bool tmpfs = ::mount("tmpfs", dir.file("out").c_str(), "tmpfs", 0, "size=1m") == 0;
    const rlim_t limit = tmpfs ? RLIM_INFINITY : rlim_t(1) << 20;
    const int status = runSpbpm({"batch", dir.file("queue.yaml")}, dir.file("run.log"), limit);
    INFO(readText(dir.file("run.log")));
    CHECK(status == 4);
    const auto files = filesOf(dir, "a");
    CHECK(files.at("a.exr").size() > 0);
    const nlohmann::json journal = journalOf(dir);
    CHECK(journal["jobs"]["a"]["state"] == "done");
    CHECK(journal["jobs"]["b"]["state"] == "failed");
    CHECK(journal["jobs"]["b"]["attempts"] == 2);  // a failed write is retried once
    const std::string reason = journal["jobs"]["b"]["reason"];
    CHECK(reason.find("b.exr") != std::string::npos);
    CHECK(reason.find(tmpfs ? "No space left on device" : "File too large") != std::string::npos);
    CHECK(journal["jobs"]["c"]["state"] == "done");
    CHECK(!fs::exists(dir.file("out/b.exr")));
    for (const auto& e : fs::directory_iterator(dir.file("out")))  // no temporary left behind
        CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
    CHECK(filesOf(dir, "a") == files);
    if (tmpfs) ::umount(dir.file("out").c_str());
}

TEST_CASE("batch --check passes a render that agrees with its reference and fails one 20 % too bright", "[batch][slow]") {
    TempDir dir;
    writeCornellBox(dir, "box", 32);
    writeText(dir.file("ref.yaml"), "output_dir: ref\njobs: [{name: box, scene: box.yaml, iterations: 1500, seed: 7}]\n");
    REQUIRE(runSpbpm({"batch", dir.file("ref.yaml")}, dir.file("ref.log")) == 0);
    FloatImage bright = readExr(dir.file("ref/box.exr"));
    for (Rgb& p : bright.pixels) p = p * 1.2f;
    writeExr(dir.file("bright.exr"), bright);
    writeText(dir.file("queue.yaml"), "output_dir: out\n"
                                      "defaults: {accuracy: 0.06, time_limit: 60, method: semisync}\n"
                                      "jobs:\n"
                                      "  - {name: good, scene: box.yaml, reference: ref/box.exr}\n"
                                      "  - {name: bad, scene: box.yaml, reference: bright.exr}\n");
    CHECK(runSpbpm({"batch", dir.file("queue.yaml"), "--check"}, dir.file("run.log")) == 5);
    INFO(readText(dir.file("run.log")));
    const nlohmann::json journal = journalOf(dir);
    CHECK(journal["jobs"]["good"]["check"]["passed"] == true);
    CHECK(journal["jobs"]["bad"]["check"]["passed"] == false);
    CHECK(journal["jobs"]["bad"]["check"]["error"].get<double>() > 0.15);
    CHECK(nlohmann::json::parse(readText(dir.file("out/report.json")))["jobs"][1]["verdict"] == "regression");
    // Without --check the same queue (now done) is not a failure.
    CHECK(runSpbpm({"batch", dir.file("queue.yaml")}, dir.file("run2.log")) == 0);
}

namespace {

/// The first of Debian's and Google's names for Chromium on the PATH.
std::string findChromium() {
    for (const char* name : {"chromium", "chromium-browser", "google-chrome"})
        if (std::system(("command -v " + std::string(name) + " >/dev/null 2>&1").c_str()) == 0) return name;
    return "";
}

/// The screenshot's pixels as RGB.
std::vector<uint8_t> readPngRgb(const std::string& path, int& width, int& height) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&image, path.c_str())) return {};
    image.format = PNG_FORMAT_RGB;
    std::vector<uint8_t> bytes(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, bytes.data(), 0, nullptr)) return {};
    width = int(image.width);
    height = int(image.height);
    return bytes;
}

size_t pixelsOfColour(const std::vector<uint8_t>& rgb, uint8_t r, uint8_t g, uint8_t b) {
    size_t n = 0;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) n += rgb[i] == r && rgb[i + 1] == g && rgb[i + 2] == b;
    return n;
}

}  // namespace

TEST_CASE("The morning report opens in headless Chromium: a card per job, its image, its plot", "[batch][report][slow]") {
    const std::string chromium = findChromium();
    if (chromium.empty()) FAIL("no Chromium on the PATH: scripts/install-deps.sh --test installs it");
    TempDir dir;
    writeCornellBox(dir, "box", 48);
    writeText(dir.file("queue.yaml"), "output_dir: out\n"
                                      "jobs:\n"
                                      "  - {name: met, scene: box.yaml, accuracy: 0.5, time_limit: 60}\n"
                                      "  - {name: short, scene: box.yaml, accuracy: 0.001, time_limit: 4}\n"
                                      "  - {name: broken, scene: missing.yaml}\n");
    CHECK(runSpbpm({"batch", dir.file("queue.yaml")}, dir.file("run.log")) == 4);
    const std::string report = dir.file("out/report.html");
    const std::string shot = (fs::current_path() / "report-screenshot.png").string();  // kept, to look at
    const std::string flags = " --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,1800 ";
    REQUIRE(std::system(("timeout 120 " + chromium + flags + "--dump-dom 'file://" + report + "' > " + dir.file("dom.html") +
                         " 2>/dev/null").c_str()) == 0);
    REQUIRE(std::system(("timeout 120 " + chromium + flags + "--screenshot='" + shot + "' 'file://" + report +
                         "' >/dev/null 2>&1").c_str()) == 0);

    // The DOM Chromium built: one card per job, with its verdict, and the
    // thumbnail and convergence plot of the jobs that rendered.
    const std::string dom = readText(dir.file("dom.html"));
    CHECK(dom.find("<section class=\"job met\">") != std::string::npos);
    CHECK(dom.find("<section class=\"job short\">") != std::string::npos);
    CHECK(dom.find("<section class=\"job failed\">") != std::string::npos);
    CHECK(dom.find("<a href=\"met.png\"><img alt=\"met\" src=\"data:image/png;base64,") != std::string::npos);  // embedded
    CHECK(dom.find("missing.yaml: cannot open the file") != std::string::npos);
    CHECK(dom.find("<polyline") != std::string::npos);  // the short job's convergence plot

    // What it drew: the three badges' colours, and the rendered thumbnails,
    // which alone bring thousands of distinct colours into a page of flat ones.
    int width = 0, height = 0;
    const std::vector<uint8_t> rgb = readPngRgb(shot, width, height);
    REQUIRE(width == 1200);
    CHECK(pixelsOfColour(rgb, 0x2a, 0x9d, 0x3a) > 200);  // met: green
    CHECK(pixelsOfColour(rgb, 0xe0, 0xa0, 0x00) > 200);  // short: amber
    CHECK(pixelsOfColour(rgb, 0xc6, 0x28, 0x28) > 200);  // failed: red
    std::set<uint32_t> colours;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3) colours.insert(uint32_t(rgb[i]) << 16 | uint32_t(rgb[i + 1]) << 8 | rgb[i + 2]);
    CHECK(colours.size() > 2000);
}
