#!/bin/bash
#SBATCH --job-name=sightline
#SBATCH --array=1-16
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
# One shard of a batch per array task. Command-line sbatch options override the lines above;
# MODELS, OUT, SHARDS (total shard count), JOBS and TIME_LIMIT override the defaults below, and
# arguments after the script name are extra plan flags: sbatch slurm-batch.sbatch --coverage 0.9
sightline batch "${MODELS:-models/}" -o "${OUT:-out}/shard-$SLURM_ARRAY_TASK_ID" \
    --shard "$SLURM_ARRAY_TASK_ID/${SHARDS:-$SLURM_ARRAY_TASK_COUNT}" \
    --jobs "${JOBS:-4}" --time-limit "${TIME_LIMIT:-600}" --max-range 5 --no-render "$@"
