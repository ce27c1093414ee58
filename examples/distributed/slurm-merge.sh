#!/bin/bash
# Merges the shards of slurm-shard.sh into one results.json, junit.xml and report; submitted by
# slurm-submit.sh to run after every array task has ended.
#SBATCH --job-name=valo-merge
#SBATCH --output=valo-merge.log
set -euo pipefail
: "${VALO:=valo}" "${SHARED:=$PWD/valo-shared}"
"$VALO" merge "$SHARED"/results/shard-* -o "$SHARED/results/all"
