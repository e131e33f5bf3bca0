#!/usr/bin/env bash
# One shard of a `render sweep` per task of a Slurm job array, one GPU per task. The sweep's
# arguments follow the script; the array's size is the number of shards:
#
#   sbatch --array=0-7 scripts/slurm/sweep.sbatch --scenario cross \
#       --vary wheel.load_torque=0,0.25,0.5,0.75 --vary inflow.velocity.1=-0.6,-0.8 \
#       --frames 600 --out out/sweep
#
# Task K of N runs the runs with index K mod N, each into OUT/run_NNNN/ (nothing else is
# written, so the tasks never write the same file). Once the array is done (or at any time,
# for what is finished so far), index the runs in OUT/sweep.csv:
#
#   render sweep --merge out/sweep
#
# Submitting the same array again skips the finished runs and resumes interrupted ones from
# their checkpoints. RENDER is the binary (default: `render` on PATH); the environment of
# the submission (VK_ICD_FILENAMES, MPS_WHEEL_ADAPTER, ...) reaches the tasks. The array
# must count from 0 in steps of 1 (--array=0-(N-1)), with N at most the number of runs.
#SBATCH --job-name=mps-wheel-sweep
#SBATCH --gres=gpu:1
#SBATCH --cpus-per-task=1
#SBATCH --output=mps-wheel-sweep-%A_%a.out
# Two minutes before the time limit, SIGINT: the run checkpoints and stops (resumable).
#SBATCH --signal=B:INT@120
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1) $0 ...}"
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 ]; then
    echo "the array must be --array=0-(N-1), counting from 0 in steps of 1" >&2
    exit 2
fi
exec "${RENDER:-render}" sweep "$@" --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
