#!/usr/bin/env bash
# One task of a gaitmap sweep as a Slurm job array. Each task runs its share of the runs
# (gaitmap reads SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT itself) into the shared
# sweep folder; a task that dies can simply be resubmitted: finished runs are skipped.
#
#   sbatch --array=0-287 --cpus-per-task=4 scripts/slurm/sweep.sbatch OUT [gaitmap sweep options]
#
# Resubmitted alone (`sbatch --array=5 … sweep.sbatch OUT …`) a task is an array of one,
# so Slurm's variables no longer say its share: it takes the task count from
# OUT/slurm/tasks, which scripts/slurm/submit writes (without that file, give
# `--shard 5/N`; gaitmap refuses a lone task otherwise). Runs another live copy holds are
# skipped with a line naming the holder (claim.json).
#
# Slurm's default MaxArraySize is 1001, so at most 1000 tasks (0-999) per array; the
# paper's 2880 runs fit in e.g. 288 tasks of 10 runs or 960 tasks of 3.
# scripts/slurm/submit does the arithmetic and chains the merge job.
#SBATCH --job-name=gaitmap-sweep
#SBATCH --output=%x-%A_%a.out
#SBATCH --cpus-per-task=1
#SBATCH --mem-per-cpu=200M
set -euo pipefail
out=${1:?usage: sweep.sbatch OUT [gaitmap sweep options]}
shift
bin=${GAITMAP_BIN:-${SLURM_SUBMIT_DIR:-.}/target/release/gaitmap}
echo "task ${SLURM_ARRAY_TASK_ID:-?} of ${SLURM_ARRAY_TASK_COUNT:-?} on $(hostname), ${SLURM_CPUS_PER_TASK:-1} cpus"
share=()
if [ "${SLURM_ARRAY_TASK_COUNT:-}" = 1 ] && [ -s "$out/slurm/tasks" ] && [[ " $* " != *" --shard"* ]]; then
  share=(--shard "$SLURM_ARRAY_TASK_ID/$(cat "$out/slurm/tasks")")
  echo "a task submitted on its own: shard ${share[1]} (from $out/slurm/tasks)"
fi
exec "$bin" sweep --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "${share[@]}" "$@"
