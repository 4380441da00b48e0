#!/bin/bash
# The merge step of docs/cluster.md: the shards' rows, in run order, under one header, are
# the rows of the unsharded sweep.
#   sbatch --dependency=afterok:$JOB examples/slurm/merge.sh
#SBATCH --job-name=cotrack-merge
#SBATCH --output=cotrack-merge-%j.log
set -euo pipefail
OUT=${OUT:-sweep-out}
parts=("$OUT"/part-*.csv)
{
  head -n 1 "${parts[0]}"
  for part in "${parts[@]}"; do tail -n +2 "$part"; done | sort -t, -k1,1n
} > "$OUT/sweep.csv.tmp"
mv "$OUT/sweep.csv.tmp" "$OUT/sweep.csv"
echo "$(($(wc -l < "$OUT/sweep.csv") - 1)) rows in $OUT/sweep.csv"
