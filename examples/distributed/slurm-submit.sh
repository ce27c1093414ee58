#!/bin/bash
# Submits the shard array, then the merge, which waits for every task to end (afterany: a shard
# whose gates failed still has results to merge).
set -euo pipefail
cd "$(dirname "$0")"
array=$(sbatch --parsable slurm-shard.sh)
sbatch --dependency="afterany:${array%%;*}" slurm-merge.sh
