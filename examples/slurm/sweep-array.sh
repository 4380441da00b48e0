#!/bin/bash
# One shard of a cotrack sweep per Slurm array task (docs/cluster.md):
#   sbatch --array=0-7 examples/slurm/sweep-array.sh
# Task I runs the runs r ≡ I (mod N) and writes $OUT/part-I.csv; a requeued task continues
# its file (--resume). Then examples/slurm/merge.sh writes $OUT/sweep.csv.
#SBATCH --job-name=cotrack-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=cotrack-sweep-%A_%a.log
set -euo pipefail
COTRACK=${COTRACK:-cotrack}             # the cotrack executable on the nodes
OUT=${OUT:-sweep-out}                   # a folder every node can write
N=${SLURM_ARRAY_TASK_COUNT:?run as a Slurm array job (sbatch --array=0-7)}
mkdir -p "$OUT"
"$COTRACK" sweep ${SCENARIO:-} --runs "${RUNS:-10000}" --seed "${SEED:-1}" --initial random:2 \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$N" --out "$OUT/part-$SLURM_ARRAY_TASK_ID.csv" --resume
