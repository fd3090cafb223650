// The `render:` block of a scene; each key can also be set on the command line,
// and the command line wins.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include "integrators/common/iteration_slice.h"
#include "integrators/common/light_component.h"

namespace spbpm {

class SceneNode;

struct RenderSettings {
    std::string integrator = "spbpm";  // spbpm | pt
    std::string method = "semisync";   // sync | async | semisync
    int threads = 0;                   // 0 = every core
    int groups = 0;                    // semisync's synchronous groups; 0 = one per thread
    std::string mapSharing = "overlapped";  // semisync: paper | overlapped
    uint64_t photonBudget = 0;         // most backward photons held at once, all maps together; 0 = one per pixel
    std::optional<double> accuracy;    // stop once the estimated error is at or below this
    double timeLimit = 600;            // seconds
    std::optional<int64_t> iterations; // stop after this many iterations (or pt samples per pixel)
    int maxDepth = 64;
    Effects effects;                   // the light components to compute (default: all)
    uint64_t seed = 1;

    // SPBPM's own settings (extensions of the spec)
    double forwardRaysPerPixel = 4.0;  // forward rays per iteration, per pixel of the image
    double alpha = 2.0 / 3.0;          // radius reduction of probabilistic PPM
    double initialRadiusPixels = 3.0;  // r_1 in pixel footprints at the backward photon
    int edgeProbes = 2;                // directions probed for the kernel's area at each backward photon

    /// The iterations this process traces: all, or a split job's task's share
    /// (set by the batch, never read from a scene).
    IterationSlice slice;

    /// Parses a list of component names ("direct,caustics", as --effects takes it).
    static Effects parseEffects(const std::string& commaList);

    /// Reads the keys present in node into *this (leaving the others as they are).
    void read(const SceneNode& node);
    /// Every setting as one line of text, in a fixed order (to tell whether two differ).
    std::string text() const;
    /// The threads to use: `threads`, or when it is 0 the CPUs Slurm gave the
    /// task (SLURM_CPUS_PER_TASK), else every core.
    int resolvedThreads() const;
};

}  // namespace spbpm
