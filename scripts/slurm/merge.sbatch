#!/usr/bin/env bash
# After every task of the sweep array: rebuild summary.csv from the run folders, run the
# statistics and write the report. Submit with --dependency=afterok:<array job id>
# (scripts/slurm/submit does). Exits 3 and lists the missing runs when some are missing.
#
#   sbatch --dependency=afterok:1234 scripts/slurm/merge.sbatch OUT
#SBATCH --job-name=gaitmap-merge
#SBATCH --output=%x-%j.out
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
set -euo pipefail
out=${1:?usage: merge.sbatch OUT}
bin=${GAITMAP_BIN:-${SLURM_SUBMIT_DIR:-.}/target/release/gaitmap}
exec "$bin" merge "$out"
