#!/bin/bash
# One shard of a valo suite as a Slurm array task: Slurm sets SLURM_ARRAY_TASK_ID (and _MIN, _MAX,
# _COUNT), which --shard auto reads (docs/suite.md, "Shards on a CI fleet"). Submitted by
# slurm-submit.sh. VALO, SUITE and SHARED may be overridden in the environment; SHARED must be a
# filesystem every node sees (the reference cache and the shards' results live there).
#SBATCH --job-name=valo-shard
#SBATCH --array=0-3
#SBATCH --cpus-per-task=2
#SBATCH --output=valo-shard-%a.log
set -euo pipefail
: "${VALO:=valo}" "${SUITE:=data/suites/default.json}" "${SHARED:=$PWD/valo-shared}"
status=0
"$VALO" suite "$SUITE" -o "$SHARED/results/shard-$SLURM_ARRAY_TASK_ID" --shard auto --cache "$SHARED/cache" -q || status=$?
test "$status" -le 1  # a failed gate is a result; bad input fails the task
