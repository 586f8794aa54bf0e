#!/bin/bash
# agrl experiment --launcher slurm: the evaluations, figures, table, videos
# and report, once every training run has ended (submitted with
# --dependency=afterok on the runs' array). Runs that failed or never
# finished are listed in the report; it covers the others.
#SBATCH --job-name=agrl-aggregate
#SBATCH --cpus-per-task=1
#SBATCH --time=0-00:11:00
#SBATCH --open-mode=append
#SBATCH --output=@OUT@/slurm/logs/aggregate-%j.out
# --sbatch-args (after agrl's defaults, so they win)
#SBATCH --partition=long
#SBATCH --account proj
set -u
exec @AGRL@ experiment --preset quick --tasks 1 --methods ours,ours-no-crm --env point --seeds 2 --first-seed 3 --eval-seed 0 --episodes 5 --steps 3000 --out @OUT@ --resume --aggregate
