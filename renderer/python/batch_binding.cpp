// spbpm.batch_status: what `spbpm batch status` shows of a queue, as data.
// (spbpm.batch itself runs the spbpm command, spbpm/__init__.py.)
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <cmath>
#include "jobs/batch.h"
#include "python/bindings.h"

namespace spbpm::python {
namespace {

py::dict jobDict(const JobStatusRow& row) {
    py::dict d;
    d["job"] = row.job;
    d["state"] = row.state;
    d["error"] = std::isfinite(row.error) ? py::cast(row.error) : py::none();
    d["accuracy"] = row.target ? py::cast(*row.target) : py::none();
    d["seconds"] = row.secondsUsed ? py::cast(*row.secondsUsed) : py::none();
    d["seconds_left"] = row.secondsLeft ? py::cast(*row.secondsLeft) : py::none();
    d["seconds_left_from_cost_model"] = row.leftFromCostModel;
    d["note"] = row.note;
    d["output"] = row.output;
    d["preview"] = row.preview;
    return d;
}

py::dict batchStatusDict(const std::filesystem::path& queue, const std::optional<std::filesystem::path>& outputDir,
                         const std::optional<std::string>& backend) {
    BatchOptions options;
    options.outputDir = outputDir ? outputDir->string() : "";
    options.backend = backend.value_or("");
    const BatchStatus status = [&] {
        py::gil_scoped_release unlocked;  // Slurm's view asks squeue
        return batchStatus(queue.string(), options);
    }();
    py::list jobs;
    for (const JobStatusRow& row : status.jobs) jobs.append(jobDict(row));
    py::dict d;
    d["backend"] = status.backend;
    d["running"] = status.running;
    d["slurm_unavailable"] = status.slurmUnavailable.empty() ? py::none() : py::cast(status.slurmUnavailable);
    d["jobs"] = jobs;
    return d;
}

}  // namespace

void bindBatch(py::module_& m) {
    m.def("batch_status", &batchStatusDict, py::arg("queue"), py::kw_only(), py::arg("output_dir") = py::none(),
          py::arg("backend") = py::none(),
          R"(What `spbpm batch status QUEUE` shows, as a dict: backend, running (a batch runs on
the queue's output folder), slurm_unavailable (why Slurm's view is missing, or
None) and jobs, in the order they run, each a dict: job, state (pending, running,
interrupted, done, failed), error (the estimated error reached, or None),
accuracy (the target), seconds, seconds_left (predicted; None when done or
failed), seconds_left_from_cost_model, note, output (its EXR) and preview (its
live preview's EXR while it renders or after an interruption, else "").)");
}

}  // namespace spbpm::python
