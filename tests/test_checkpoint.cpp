// Checkpoints: the film and the stats come back exactly, a damaged or foreign
// checkpoint is refused, and a render resumed from one is the render that was
// never stopped.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include "integrators/render_loop.h"
#include "output/checkpoint.h"
#include "output/stats_json.h"
#include "render_check.h"
#include "temp_dir.h"
#include "film/error_estimate.h"

using namespace spbpm;
using spbpm::test::TempDir;

namespace {

struct ShortRender {
    std::unique_ptr<Scene> scene = test::loadProjectScene("scenes/cornell-box/scene.yaml", 24);
    RenderSettings settings = [this] {
        RenderSettings s = RenderSettings::ofScene(*scene);
        s.spbpm.method = ParallelMethod::Sync;  // one group: the image does not depend on where phases end
        s.threads = 2;
        return s;
    }();
    std::string sceneFile = std::string(SPBPM_SOURCE_DIR) + "/scenes/cornell-box/scene.yaml";
    std::string fingerprint = estimatorFingerprint(sceneFile, 24, 24, settings);

    RenderStats render(FilmAccumulator& film, int64_t iterations, RenderStats resumed = {}) const {
        RenderSettings s = settings;
        s.iterations = iterations;
        return renderProgressively(*scene, s, film, {}, std::move(resumed));
    }
    FilmAccumulator film() const { return makeFilm(*scene, settings); }
};

bool samePixels(const FloatImage& a, const FloatImage& b) {
    for (size_t i = 0; i < a.pixels.size(); ++i)
        if (a.pixels[i].r != b.pixels[i].r || a.pixels[i].g != b.pixels[i].g || a.pixels[i].b != b.pixels[i].b) return false;
    return a.pixels.size() == b.pixels.size();
}

void corruptByte(const std::string& path, long offset) {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(offset);
    char c = 0;
    f.read(&c, 1);
    f.seekp(offset);
    c = char(c ^ 0x5a);
    f.write(&c, 1);
}

}  // namespace

TEST_CASE("A checkpoint restores the film and the stats exactly", "[checkpoint]") {
    ShortRender r;
    TempDir dir;
    FilmAccumulator film = r.film();
    const RenderStats stats = r.render(film, 70);
    writeCheckpoint(dir.file("c"), r.fingerprint, stats, film);

    FilmAccumulator restored = r.film();
    auto back = readCheckpoint(dir.file("c"), r.fingerprint, restored);
    REQUIRE(back);
    CHECK(restored.iterations() == 70);
    CHECK(samePixels(restored.image(), film.image()));
    CHECK(estimatedError(restored) == estimatedError(film));
    CHECK(errorImage(restored) == errorImage(film));
    CHECK(statsToJson(*back, "s") == statsToJson(stats, "s"));  // every field, every history point
    CHECK(!readCheckpoint(dir.file("none"), r.fingerprint, restored));
}

TEST_CASE("A damaged checkpoint, or one of another estimator, is refused and the film left alone", "[checkpoint]") {
    ShortRender r;
    TempDir dir;
    FilmAccumulator film = r.film();
    const RenderStats stats = r.render(film, 8);
    writeCheckpoint(dir.file("c"), r.fingerprint, stats, film);
    FilmAccumulator other = r.film();

    RenderSettings seeded = r.settings;
    seeded.seed = 2;
    CHECK_THROWS_WITH(readCheckpoint(dir.file("c"), estimatorFingerprint(r.sceneFile, 24, 24, seeded), other),
                      Catch::Contains("another scene file or estimator settings"));
    RenderSettings moreThreads = r.settings;
    moreThreads.threads = 1;
    moreThreads.spbpm.method = ParallelMethod::SemiSync;
    CHECK(estimatorFingerprint(r.sceneFile, 24, 24, moreThreads) == r.fingerprint);  // how it is parallelized does not matter
    CHECK(estimatorFingerprint(r.sceneFile, 24, 32, r.settings) != r.fingerprint);

    corruptByte(dir.file("c"), 5000);
    CHECK_THROWS_AS(readCheckpoint(dir.file("c"), r.fingerprint, other), CheckpointError);
    CHECK_THROWS_WITH(readCheckpoint(dir.file("c"), r.fingerprint, other), Catch::Contains("corrupt"));
    std::filesystem::resize_file(dir.file("c"), 100);
    CHECK_THROWS_AS(readCheckpoint(dir.file("c"), r.fingerprint, other), CheckpointError);
    CHECK(other.iterations() == 0);
}

TEST_CASE("A render resumed from a checkpoint is the render that was never stopped", "[checkpoint]") {
    ShortRender r;
    TempDir dir;
    FilmAccumulator whole = r.film();
    const RenderStats straight = r.render(whole, 96);

    FilmAccumulator first = r.film();
    const RenderStats part = r.render(first, 40);
    writeCheckpoint(dir.file("c"), r.fingerprint, part, first);
    FilmAccumulator resumedFilm = r.film();
    auto resumedStats = readCheckpoint(dir.file("c"), r.fingerprint, resumedFilm);
    REQUIRE(resumedStats);
    const RenderStats rest = r.render(resumedFilm, 96, *resumedStats);

    CHECK(rest.iterations == 96);
    CHECK(samePixels(resumedFilm.image(), whole.image()));
    CHECK(estimatedError(resumedFilm) == estimatedError(whole));
    CHECK(rest.counts.backwardPaths == straight.counts.backwardPaths);
    CHECK(rest.counts.forwardRays == straight.counts.forwardRays);
    CHECK(rest.seconds >= part.seconds);
    CHECK(rest.history.front().seconds == part.history.front().seconds);  // the history goes on
}

TEST_CASE("A render run in several goes is the render of all its iterations in one", "[checkpoint]") {
    ShortRender r;
    FilmAccumulator whole = r.film();
    const RenderStats straight = r.render(whole, 70);

    FilmAccumulator film = r.film();
    ProgressiveRender render(*r.scene, r.settings, film);
    CHECK(std::isinf(render.stats().estimatedError));  // none before an iteration
    for (int64_t until : {1, 5, 64, 70}) {
        const RenderStats& s = render.run(StoppingRule{INFINITY, until, std::nullopt});
        CHECK(s.stopReason == "iterations");
        CHECK(s.iterations == until);
        CHECK(s.history.back().iterations == until);
    }
    CHECK(samePixels(film.image(), whole.image()));
    CHECK(render.stats().estimatedError == straight.estimatedError);
    CHECK(render.stats().counts.forwardRays == straight.counts.forwardRays);

    // A stop asked for before a phase renders none, and adds no history point.
    const size_t points = render.stats().history.size();
    RenderHooks stop;
    stop.interrupted = [] { return true; };
    const RenderStats& stopped = render.run(StoppingRule{INFINITY, 1000, std::nullopt}, stop);
    CHECK(stopped.stopReason == "interrupted");
    CHECK(stopped.iterations == 70);
    CHECK(stopped.history.size() == points);

    // Asked for by the progress callback, it is seen before the next phase.
    RenderHooks callback;
    bool asked = false;
    int64_t askedAt = 0;
    callback.progress = [&](const RenderStats& s) { asked = true, askedAt = s.iterations; };
    callback.interrupted = [&] { return asked; };
    const RenderStats& after = render.run(StoppingRule{1e9, std::nullopt, std::nullopt}, callback);
    CHECK(after.stopReason == "interrupted");
    CHECK(after.iterations == askedAt);
}
