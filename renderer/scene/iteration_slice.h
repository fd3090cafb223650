// Which of a render's iterations one process traces. A render on one machine
// traces them all; the K tasks of a split job (spbpm batch on Slurm) trace
// one slice each, task k the global iterations k, k + K, k + 2K, ... Every
// iteration keeps its global index, and with it its random numbers and its
// radius, so the tasks' films summed are the film of one long render: its bias
// shrinks with the total number of iterations, not with each task's.
#pragma once
#include <cstdint>
#include <string>

namespace spbpm {

struct IterationSlice {
    int64_t task = 0;   // 0 <= task < tasks
    int64_t tasks = 1;

    /// The global index of this slice's local iteration (0-based, in the order traced).
    int64_t global(int64_t local) const { return task + tasks * local; }
    /// The inverse: the local index of one of this slice's global iterations.
    int64_t local(int64_t global) const { return (global - task) / tasks; }
    /// How many of global iterations 0 .. n-1 are this slice's.
    int64_t share(int64_t n) const { return n > task ? (n - task + tasks - 1) / tasks : 0; }
    bool whole() const { return tasks == 1; }
    /// "task k of K" (1-based, for people).
    std::string text() const { return "task " + std::to_string(task + 1) + " of " + std::to_string(tasks); }
};

}  // namespace spbpm
