// A batch queue file: where the renders go, the settings every job shares, and
// the jobs. Read the way a scene is: every key validated, and every error naming
// the file, line, column and key (see docs/scene-format.md, "Batch queues").
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "output/render_outputs.h"
#include "integrators/render_settings.h"
#include "core/scene_node.h"
#include "scene/scene_file.h"

namespace spbpm {

/// One scene to render, with its own settings over the queue's defaults.
struct Job {
    std::string name;
    std::string scene;      // the scene file, resolved against the queue file's folder: an absolute path
    std::string reference;  // an EXR to check the render against (--check); "" for none
    int priority = 0;       // higher runs first; equal priorities run in file order
    int retries = 1;        // re-attempts after a crash or a failed write
    int split = 1;          // on Slurm, the tasks that render it together (IterationSlice)
    OutputSet outputs;      // which images; NAME.json and NAME.log are always written
    SceneDefines defines;   // a Mitsuba XML scene's $NAMEs (as -D): the defaults', then the job's
    SourceLocation where;   // the job's entry in the queue file

    /// The scene's own `render:` settings, then the queue's defaults, then the job's.
    RenderSettings settingsOver(const RenderSettings& sceneSettings) const;
    /// What the job's render depends on, as text: the scene file (its path and
    /// the hash of its bytes), the outputs and the settings the queue gives it
    /// (not priority or retries). A finished job whose text changed is rendered again.
    std::string specText() const;
    /// "; defines A=1 B=2" ("" for none), in specText.
    std::string definesText() const;

    std::vector<SceneNode> settingLayers;  // the defaults, then the job's entry
};

/// What `sbatch` is told for every job of the queue (docs/scene-format.md,
/// "Running on Slurm"); empty: the cluster's default.
struct SlurmOptions {
    std::string partition, account, time;  // -p, -A, -t (the wall time of one task)
    int cpusPerTask = 0;                    // -c; 0: the cluster's default
    std::vector<std::string> extraArgs;     // passed to sbatch as they are
};

struct Queue {
    std::string file;       // the queue file itself
    std::string outputDir;  // resolved against the queue file's folder: an absolute path
    double checkpointInterval = 300;  // seconds between a running job's checkpoints
    double previewInterval = 30;      // seconds between a running job's previews (and at each checkpoint); 0: none
    std::string backend = "local";    // local | slurm
    SlurmOptions slurm;
    std::vector<Job> jobs;  // in the order they run: priority, then file order

    /// Reads and validates a queue file; throws SceneError at the first error.
    static Queue load(const std::string& path);
    const Job* find(const std::string& name) const;
};

}  // namespace spbpm
