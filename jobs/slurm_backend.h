// `spbpm batch QUEUE --backend slurm`: the queue's jobs run on a Slurm cluster,
// scheduled by Slurm itself. Each priority level of the queue is one job array
// (a task per job); a job with `split: K` is an array of K tasks, each
// rendering one slice of the iterations, and a merge job that depends on it.
// The tasks run `spbpm batch task` on the nodes, which renders the job in a
// process of its own, as the local backend does, and updates the shared
// journal and report under an flock. Crashes are retried, and a task stopped
// by a signal (scancel, preemption, its wall time) resumes from its
// checkpoint, by requeueing itself; `spbpm batch cancel` stops the queue for good.
// The output folder must be shared by every node (docs/slurm.md).
#pragma once
#include <map>
#include <string>
#include "jobs/batch.h"
#include "jobs/journal.h"
#include "jobs/queue.h"

namespace spbpm {

/// Submits every job of the queue that is not done (or whose entry changed)
/// and returns once Slurm has them; refuses while the queue's jobs are still
/// pending or running on Slurm.
int submitToSlurm(const Queue& queue);

/// `spbpm batch task`: one array task, inside its allocation. task is the
/// split job's task index (SLURM_ARRAY_TASK_ID), 0 for an unsplit job.
int runSlurmTask(const Queue& queue, const std::string& jobName, int64_t task);

/// `spbpm batch merge`: a split job's merge, once every task has ended.
int runSlurmMerge(const Queue& queue, const std::string& jobName);

/// `spbpm batch cancel`: cancels the queue's Slurm jobs; the tasks
/// checkpoint and do not requeue. The next submission resumes them.
int cancelOnSlurm(const Queue& queue);

/// Slurm's view of each job of the queue that Slurm still knows, by name:
/// "pending", "running", "requeued" (pending again after a restart), "failed", ...;
/// for a split job, its tasks' states counted and its merge's.
std::map<std::string, std::string> slurmView(const Queue& queue, const Journal& journal);

}  // namespace spbpm
