// spbpm.Renderer: a render driven from Python, in as many runs as the caller
// likes (iterate(n) for a notebook, run() to the settings' limits). The GIL
// is released while it renders; between phases (about a second) it calls the
// progress callback, and sees Ctrl-C and a callback's exception, which stop it.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <atomic>
#include <cmath>
#include <thread>
#include "film/error_estimate.h"
#include "integrators/render_loop.h"
#include "output/progress_line.h"
#include "output/provenance.h"
#include "output/render_outputs.h"
#include "output/stats_json.h"
#include "python/bindings.h"

namespace spbpm::python {
namespace {

py::object finiteOrNone(double x) { return std::isfinite(x) ? py::cast(x) : py::none(); }

/// What a progress callback is given.
py::dict progressDict(const RenderStats& s, const StoppingRule& stop) {
    py::dict d;
    d["seconds"] = s.seconds;
    d["iterations"] = s.iterations;
    d["estimated_error"] = finiteOrNone(s.estimatedError);
    d["accuracy"] = stop.accuracy ? py::cast(*stop.accuracy) : py::none();
    d["time_limit"] = finiteOrNone(stop.timeLimit);
    d["forward_rays"] = s.counts.forwardRays;
    d["backward_paths"] = s.counts.backwardPaths;
    d["line"] = progressLine(s, stop.accuracy);
    return d;
}

/// The render loop's hooks for one run from Python. Each takes the GIL for
/// what it does in Python; the error it catches (the callback's, or
/// KeyboardInterrupt) stops the render and is raised when the run returns.
/// It lives, and dies, where the GIL is held.
class PythonHooks {
public:
    PythonHooks(py::object progress, const StoppingRule& stop) : progress_(std::move(progress)), stop_(stop) {}

    RenderHooks hooks() {
        RenderHooks h;
        if (!progress_.is_none()) h.progress = [this](const RenderStats& s) { callProgress(s); };
        h.interrupted = [this] { return stopRequested(); };
        return h;
    }
    /// Raises what stopped the render, if Python stopped it with an error.
    void raiseError() {
        if (error_) throw *error_;
    }

private:
    void callProgress(const RenderStats& s) {
        py::gil_scoped_acquire gil;
        if (error_ || stopped_) return;
        try {
            const py::object answer = progress_(progressDict(s, stop_));
            stopped_ = !answer.is_none() && !py::bool_(answer);  // False stops the render
        } catch (py::error_already_set& e) {
            error_ = std::move(e);
        }
    }
    bool stopRequested() {
        if (error_ || stopped_) return true;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) error_ = py::error_already_set();  // Ctrl-C: KeyboardInterrupt
        return error_.has_value();
    }

    py::object progress_;
    StoppingRule stop_;
    std::optional<py::error_already_set> error_;
    bool stopped_ = false;
};

class Renderer {
public:
    Renderer(const LoadedScene& scene, const py::kwargs& overrides)
        : scene_(scene), settings_(withOverrides(scene.settings, overrides)), film_(makeFilm(*scene.scene, settings_)) {
        py::gil_scoped_release unlocked;  // SPBPM's pilots render for a while
        provenance_ = provenanceOf(*scene_.scene, scene_.path, scene_.defines, settings_, utcNow());
        render_ = std::make_unique<ProgressiveRender>(*scene_.scene, settings_, film_);
    }

    void iterate(int64_t n, const py::object& progress) {
        if (n < 1) throw std::invalid_argument("iterate: n must be at least 1, not " + std::to_string(n));
        run(StoppingRule{INFINITY, film_.iterations() + n, std::nullopt}, progress);
    }
    /// The settings' limits, or those given (read and checked as settings are).
    void runToLimits(const py::object& progress, const py::kwargs& limits) {
        for (const auto& [key, value] : limits) {
            const std::string name = key.cast<std::string>();
            if (name != "time_limit" && name != "accuracy" && name != "iterations")
                throw py::type_error("run() takes the limits time_limit, accuracy and iterations, not '" + name + "'");
        }
        TraceSettings limited = settings_;
        limited.read(settingsLayer(limits, "spbpm.Renderer.run"));
        run(StoppingRule::of(limited), progress);
    }

    py::array_t<float> image() const { return toArray(readable().image()); }
    py::object error() const {
        if (!std::isfinite(render_->stats().estimatedError)) return py::none();
        return toArray(errorImage(readable()), film_.sums().width, film_.sums().height);
    }
    py::dict layers() const {
        py::dict d;
        const FilmAccumulator& film = readable();
        for (int c = 0; c < kLightComponents; ++c)
            if (render_->stats().effects.active.has(LightComponent(c)))
                d[py::str(std::string(toString(LightComponent(c))))] = toArray(film.componentImage(LightComponent(c)));
        return d;
    }
    py::object stats() const {
        readable();
        Provenance provenance = record();
        provenance.ended = utcNow();
        return py::module_::import("json").attr("loads")(statsToJson(render_->stats(), scene_.path, &provenance));
    }
    void save(const std::filesystem::path& path, bool png) const {
        readable();
        py::gil_scoped_release unlocked;
        prepareOutputFolder(path.string());
        writeRenderOutputs(path.string(), film_, render_->stats(), record(), {true, png});
    }
    int64_t iterations() const { return readable().iterations(); }
    py::dict settings() const { return settingsDict(settings_); }
    const RenderStats& renderStats() const {
        readable();
        return render_->stats();
    }

private:
    /// The provenance as of now. The runs' limits were the caller's, so its
    /// settings hold the film's iterations: a replay renders as many.
    Provenance record() const {
        Provenance p = provenance_;
        if (film_.iterations() > 0) {
            RenderSettings rendered = settings_;
            rendered.iterations = film_.iterations();
            p.settings = settingsJson(rendered);
        }
        return p;
    }

    static RenderSettings withOverrides(RenderSettings settings, const py::kwargs& overrides) {
        settings.read(settingsLayer(overrides, "spbpm.Renderer"));
        return settings;
    }

    void run(const StoppingRule& stop, const py::object& progress) {
        if (rendering_.exchange(true)) throw std::runtime_error("this Renderer is rendering already");
        renderingThread_ = std::this_thread::get_id();
        PythonHooks hooks(progress, stop);
        const RenderHooks renderHooks = hooks.hooks();
        {
            py::gil_scoped_release unlocked;
            try {
                render_->run(stop, renderHooks);
            } catch (...) {
                rendering_ = false;
                throw;
            }
        }
        rendering_ = false;
        hooks.raiseError();
    }
    /// The film, to read: between runs, or from the rendering thread's progress
    /// callback (between phases, the film holds whole iterations).
    const FilmAccumulator& readable() const {
        if (rendering_ && renderingThread_ != std::this_thread::get_id())
            throw std::runtime_error("this Renderer is rendering (in another thread): read it from its progress callback or after");
        return film_;
    }

    LoadedScene scene_;
    RenderSettings settings_;
    FilmAccumulator film_;
    Provenance provenance_;  // its files hashed as the render begins
    std::unique_ptr<ProgressiveRender> render_;
    std::atomic<bool> rendering_ = false;
    std::thread::id renderingThread_;
};

}  // namespace

void bindRender(py::module_& m) {
    py::class_<Renderer>(m, "Renderer", R"(A render in progress, driven step by step.

Renderer(scene, **overrides): the scene's settings under these overrides (the
keys of its render block). Making it runs SPBPM's pilots. Every run adds to the
same film, and the image is the one a single render of all the iterations makes.)")
        .def(py::init<const LoadedScene&, const py::kwargs&>(), py::arg("scene"))
        .def("iterate", &Renderer::iterate, py::arg("n") = 1, py::kw_only(), py::arg("progress") = py::none(),
             "Renders n more iterations. progress: as for run().")
        .def("run", &Renderer::runToLimits, py::kw_only(), py::arg("progress") = py::none(),
             R"(run(*, progress=None, time_limit=None, accuracy=None, iterations=None)

Renders until the settings' time limit (seconds of every run together), accuracy or
iteration count (the film's), or these instead where given (checked as settings are).

progress(info) is called about once a second with a dict: seconds, iterations,
estimated_error (None until it exists), accuracy, time_limit, forward_rays,
backward_paths and line (the command's progress line). Returning False stops the
render; an exception it raises stops it and is raised here. Ctrl-C stops it and
raises KeyboardInterrupt. The iterations rendered so far stay in the film.)")
        .def("image", &Renderer::image, "The image so far: an H x W x 3 float32 array, linear RGB.")
        .def("error", &Renderer::error,
             "The estimated RMS error of each pixel's luminance (the EXR's error.Y): H x W float32, "
             "None until the estimate exists (64 iterations).")
        .def("layers", &Renderer::layers,
             "The light components computed, by name (direct, indirect, caustics, volume): H x W x 3 arrays that sum to the image.")
        .def("stats", &Renderer::stats, "What the render did: the record the command writes to OUT.json, as a dict.")
        .def("save", &Renderer::save, py::arg("path"), py::kw_only(), py::arg("png") = true,
             "Writes PATH (the EXR with its layers), its .png and its .json, as `spbpm render -o PATH` does.")
        .def_property_readonly("iterations", &Renderer::iterations, "The iterations in the film.")
        .def_property_readonly("estimated_error", [](const Renderer& r) { return finiteOrNone(r.renderStats().estimatedError); },
                               "The estimated relative RMS error of the image (None until it exists).")
        .def_property_readonly("seconds", [](const Renderer& r) { return r.renderStats().seconds; },
                               "Seconds spent rendering, pilots included.")
        .def_property_readonly("settings", &Renderer::settings, "The render's settings, by key.");
}

}  // namespace spbpm::python
