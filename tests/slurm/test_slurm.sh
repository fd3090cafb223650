#!/usr/bin/env bash
# `spbpm batch --backend slurm` against a real Slurm: starts a one-node
# cluster on this machine (cluster.sh), then
#   1. runs a queue of three jobs, and checks that each is done with its
#      outputs, in the journal, the report and `batch status`;
#   2. renders a job split in 2 tasks and the same job unsplit, with the same
#      seed and total iterations: the merged image must be the unsplit one (the
#      tasks trace its iterations between them); and a split job with a target,
#      which its tasks must meet together;
#   3. cancels a task mid-render (scancel), then crashes its render: each
#      time it must requeue itself and resume from its checkpoint.
# Prints the time per task and the merge's; stops the cluster however it ends.
#
#   test_slurm.sh PATH/TO/spbpm
set -euo pipefail
spbpm=$(realpath "${1:?usage: test_slurm.sh PATH/TO/spbpm}")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d /tmp/spbpm-slurm.XXXXXX)
cluster=$work/cluster

finish() {
  local status=$?
  bash "$here/cluster.sh" stop "$cluster" || true
  if [ "$status" -eq 0 ]; then rm -rf "$work"; else echo "test_slurm: FAILED; files kept in $work" >&2; fi
}
trap finish EXIT
eval "$(bash "$here/cluster.sh" start "$cluster")"

fail() { echo "test_slurm: $*" >&2; exit 1; }

# The project's scenes at 48x48 pixels.
for scene in cornell-box fog-box; do
  sed -e 's/width: 256/width: 48/; s/height: 256/height: 48/' "$root/scenes/$scene/scene.yaml" > "$work/$scene.yaml"
done

# Waits (at most $1 seconds) until Slurm has no job pending or running.
wait_for_slurm() {
  local deadline=$((SECONDS + $1))
  while [ -n "$(squeue --noheader)" ]; do
    [ "$SECONDS" -lt "$deadline" ] || { squeue; fail "Slurm's jobs did not end within $1 s"; }
    sleep 1
  done
}

# The value of KEY in the journal record of JOB (a flat string or number).
record() { # JOURNAL JOB KEY
  sed -n "/^    \"$2\": {/,/^    }/p" "$1" |
    sed -n -e "s/^      \"$3\": \"\(.*\)\",\{0,1\}$/\1/p" -e "s/^      \"$3\": \([0-9.eE+-]*\),\{0,1\}$/\1/p"
}

json_number() { # FILE KEY
  sed -n "s/^  \"$2\": \([0-9.eE+-]*\),\{0,1\}$/\1/p" "$1" | head -n 1
}

# 1. A queue of three jobs.
cat > "$work/three.yaml" <<EOF
output_dir: three
backend: slurm
slurm: {cpus_per_task: 1, time: "10:00"}
defaults: {time_limit: 60, method: sync}
jobs:
  - {name: cornell, scene: cornell-box.yaml, accuracy: 0.06, priority: 1}
  - {name: fog, scene: fog-box.yaml, accuracy: 0.10}
  - {name: counted, scene: cornell-box.yaml, iterations: 200}
EOF
"$spbpm" batch "$work/three.yaml"
wait_for_slurm 300
for job in cornell fog counted; do
  [ "$(record "$work/three/journal.json" $job state)" = done ] || fail "job $job is not done: $(cat "$work/three/journal.json")"
  for ext in exr png json log; do [ -s "$work/three/$job.$ext" ] || fail "$job.$ext is missing"; done
  grep -q "\"$job\"" "$work/three/report.json" || fail "the report has no $job"
done
ls "$work/three"/slurm-*_*.log > /dev/null || fail "no per-task Slurm logs in the output folder"
"$spbpm" batch status "$work/three.yaml" | tee "$work/status.txt"
[ "$(grep -c ' done .*completed' "$work/status.txt")" -eq 3 ] || fail "status does not show the three jobs done and completed on Slurm"
"$spbpm" batch "$work/three.yaml" | grep -q "every job of the queue is done" || fail "a second submission would render again"

# 2. A split job against the same job unsplit, and a split job to a target.
cat > "$work/split.yaml" <<EOF
output_dir: split
backend: slurm
checkpoint_interval: 2
slurm: {cpus_per_task: 1}
defaults: {time_limit: 120, method: sync, seed: 7}
jobs:
  - {name: whole, scene: cornell-box.yaml, iterations: 600}
  - {name: halves, scene: cornell-box.yaml, iterations: 600, split: 2}
  - {name: together, scene: cornell-box.yaml, accuracy: 0.025, split: 2, seed: 8}
EOF
"$spbpm" batch "$work/split.yaml"
wait_for_slurm 400
for job in whole halves together; do
  [ "$(record "$work/split/journal.json" $job state)" = done ] || fail "job $job is not done: $(cat "$work/split/journal.json")"
done
[ "$(json_number "$work/split/halves.json" iterations)" = 600 ] || fail "the merged render has not 600 iterations"
difference=$("$spbpm" compare "$work/split/halves.exr" "$work/split/whole.exr" | sed -n 's/relative_rms_error //p')
echo "split in 2 against unsplit, same 600 iterations: relative RMS difference $difference"
awk -v d="$difference" 'BEGIN { exit !(d < 1e-4) }' || fail "the merged image differs from the unsplit one by $difference"
grep -q '"stop_reason": "accuracy"' "$work/split/together.json" || fail "the split job to a target did not stop at it"
grep -q "together: error" "$work/split/together.task-0.log" || fail "the tasks did not test the target together"
error=$(json_number "$work/split/together.json" estimated_error)
awk -v e="$error" 'BEGIN { exit !(e <= 0.025) }' || fail "the merged estimate $error is above the target 0.025"
# Against the unsplit render, itself noisy: the check of `spbpm batch --check`.
truth=$("$spbpm" compare "$work/split/together.exr" "$work/split/whole.exr" | sed -n 's/relative_rms_error //p')
whole_error=$(json_number "$work/split/whole.json" estimated_error)
echo "split to 2.5%: estimated $error; against the unsplit render (itself estimated $whole_error): $truth"
awk -v t="$truth" -v a="$error" -v b="$whole_error" 'BEGIN { exit !(t <= 1.5 * sqrt(a * a + b * b)) }' ||
  fail "the split render is further from the unsplit one ($truth) than both their errors allow"
grep -h "together:\|finished" "$work/split"/together.task-*.log
echo "whole, 1 CPU: $(json_number "$work/split/whole.json" seconds) s for 600 iterations"
for job in halves together; do
  for task in 0 1; do
    echo "$job task $task: $(json_number "$work/split/.spbpm/$job.task-$task.status.json" iterations) iterations in $(json_number "$work/split/.spbpm/$job.task-$task.status.json" seconds) s"
  done
done
grep -h "merged" "$work/split"/slurm-*.log

# 3. A task cancelled mid-render requeues itself and resumes from its
#    checkpoint; so does one whose render crashes (within its retries).
cat > "$work/cancel.yaml" <<EOF
output_dir: cancel
backend: slurm
checkpoint_interval: 2
slurm: {cpus_per_task: 2}
jobs:
  - {name: long, scene: cornell-box.yaml, time_limit: 40, method: sync, retries: 1}
EOF
"$spbpm" batch "$work/cancel.yaml"
id=$(record "$work/cancel/journal.json" long slurm_job)

# Waits until the job renders (its attempt $1) and has checkpointed.
wait_for_rendering() {
  local deadline=$((SECONDS + 120))
  until [ "$(record "$work/cancel/journal.json" long attempts)" = "$1" ] &&
        [ "$(record "$work/cancel/journal.json" long state)" = running ] &&
        [ "$(grep -c "attempt $1:" "$work/cancel/long.log" 2>/dev/null)" -ge 1 ] &&
        [ "$(grep -c " it [0-9]" "$work/cancel/long.log" 2>/dev/null)" -ge "$1" ]; do
    [ "$SECONDS" -lt "$deadline" ] || fail "job long did not render (attempt $1)"
    sleep 1
  done
  sleep 3  # a checkpoint or two more
}

# Waits until the task has requeued itself for the $1-th time, then lets it start at once.
wait_for_requeue() {
  local deadline=$((SECONDS + 60))
  until [ "$(record "$work/cancel/journal.json" long state)" = interrupted ] &&
        [ "$(squeue --noheader --states=pending -O RestartCnt -j "$id" 2>/dev/null | tr -d ' ')" = "$1" ]; do
    [ "$SECONDS" -lt "$deadline" ] || fail "task $id was not requeued (restart $1)"
    sleep 1
  done
  echo "task $id requeued: $(record "$work/cancel/journal.json" long reason)"
  scontrol update JobId="$id" StartTime=now  # skip Slurm's hold of a requeued job (two minutes): a test has no time for it
}

wait_for_rendering 1
scancel "$id"
wait_for_requeue 1
wait_for_rendering 2
# The render's process (the task's child, also spbpm) dies of a segfault.
render=""
for pid in $(pgrep -f "batch task $work/cancel.yaml"); do
  [ "$(ps -o comm= -p "$(ps -o ppid= -p "$pid" | tr -d ' ')")" = spbpm ] && render=$pid
done
[ -n "$render" ] || fail "no render process to crash"
kill -SEGV "$render"
wait_for_requeue 2
record "$work/cancel/journal.json" long reason | grep -q "Segmentation fault; requeued" || fail "the crash is not the reason"
wait_for_slurm 180
[ "$(record "$work/cancel/journal.json" long state)" = done ] || fail "job long did not finish: $(cat "$work/cancel/journal.json")"
[ "$(record "$work/cancel/journal.json" long attempts)" = 3 ] || fail "job long did not run three times"
[ "$(grep -c "resuming from the checkpoint" "$work/cancel/long.log")" = 2 ] || fail "the requeued task did not resume from its checkpoint, twice"
grep "resuming from the checkpoint" "$work/cancel/long.log"
grep -q '"stop_reason": "time_limit"' "$work/cancel/long.json" || fail "the resumed job did not stop at its time limit"
echo "long: $(json_number "$work/cancel/long.json" seconds) s rendered in all, of a 40 s time limit"
echo "test_slurm: all passed"
