// The render settings every integrator reads (Tungsten's TraceSettings): when a
// render stops, on how many threads, the paths' length, the light components
// and the random seed. An integrator's own settings sit beside it
// (integrators/spbpm/spbpm_settings.h); integrators/render_settings.h holds all
// of them, read from a scene's `render:` block, a queue's layers and the
// command line alike.
//
// Keys of the `render` block:
// | key          | default  | range                               | meaning                                      |
// |--------------|----------|-------------------------------------|----------------------------------------------|
// | threads      | 0        | [0, 4096]                           | worker threads; 0 = every core               |
// | accuracy     | none     | [1e-6, 10]                          | stop once the estimated error is at or below |
// | time_limit   | 600      | [0, 1e9]                            | seconds                                      |
// | iterations   | none     | [1, 2e9]                            | stop after this many (pt: samples per pixel) |
// | max_depth    | 64       | [1, 65535]                          | the most path segments, counted as Mitsuba   |
// | effects      | all four | direct, indirect, caustics, volume  | the light components to compute              |
// | seed         | 1        | [0, 2^53]                           | the random seed                              |
// | sampler      | independent | independent, stratified          | a camera path's numbers (stratified_sequence.h) |
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include "core/enum_names.h"
#include "scene/iteration_slice.h"
#include "scene/light_component.h"

namespace spbpm {

class SceneNode;

/// How a camera path draws its first decisions: from its pixel's stratified
/// pairs (core/stratified_sequence.h), or independently (Mitsuba's
/// `independent` sampler).
enum class PathSampler { Stratified, Independent };
inline constexpr EnumNames<PathSampler, 2> kPathSamplerNames{{{{PathSampler::Stratified, "stratified"},
                                                                {PathSampler::Independent, "independent"}}}};

struct TraceSettings {
    int threads = 0;                    // 0 = every core
    std::optional<double> accuracy;     // stop once the estimated error is at or below this
    double timeLimit = 600;             // seconds
    std::optional<int64_t> iterations;  // stop after this many iterations (or pt samples per pixel)
    int maxDepth = 64;
    Effects effects;                    // the light components to compute (default: all)
    uint64_t seed = 1;
    PathSampler sampler = PathSampler::Independent;
    /// The iterations this process traces: all, or a split job's task's share
    /// (set by the batch, never read from a scene).
    IterationSlice slice;

    /// Reads the keys of the table above that node has (leaving the others as
    /// they are); the caller finishes the node.
    void read(const SceneNode& node);
    /// Every setting as text, in a fixed order (to tell whether two differ).
    std::string text() const;
    /// The threads to use: `threads`, or when it is 0 the CPUs Slurm gave the
    /// task (SLURM_CPUS_PER_TASK), else every core.
    int resolvedThreads() const;
};

}  // namespace spbpm
