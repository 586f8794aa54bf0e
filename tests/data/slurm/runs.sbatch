#!/bin/bash
# agrl experiment --launcher slurm: the training runs, one per array index.
# Each task runs `agrl train` into its run directory and resumes from its
# checkpoint when it has one. SIGUSR1 (sent before the time limit) and
# SIGTERM (preemption, `scancel --batch --signal=TERM`) are passed to agrl,
# which checkpoints and stops; the task then requeues itself, and the next
# attempt resumes bit for bit. A run that fails leaves DIR/failed and the
# task ends with status 0, so that the aggregate (afterok on this array)
# still runs and reports it.
#SBATCH --job-name=agrl-runs
#SBATCH --cpus-per-task=1
#SBATCH --time=0-00:16:00
#SBATCH --open-mode=append
#SBATCH --output=@OUT@/slurm/logs/runs-%A_%a.out
#SBATCH --array=0-3
#SBATCH --requeue
#SBATCH --signal=B:USR1@300
# --sbatch-args (after agrl's defaults, so they win)
#SBATCH --partition=long
#SBATCH --account proj
set -u
AGRL=@AGRL@
task="${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"

stop_signal=
child=
forward() {
  stop_signal=$1
  if [ -n "$child" ]; then kill -s "$1" "$child" 2>/dev/null; fi
}
trap 'forward TERM' TERM
trap 'forward USR1' USR1

# run DIR ARGS...: agrl train ARGS into DIR; records DIR/done or DIR/failed.
run() {
  local dir=$1 rc start=$SECONDS
  shift
  local resume=()
  if [ -f "$dir/checkpoints/last.h5" ]; then
    resume=(--resume)
  elif [ -d "$dir" ]; then  # begun but never checkpointed: start again
    find "$dir" -mindepth 1 -maxdepth 1 ! -name method.yaml -exec rm -rf {} +
  fi
  mkdir -p "$dir" && rm -f "$dir/failed"
  echo "agrl-runs $task on $(hostname), attempt $((${SLURM_RESTART_COUNT:-0} + 1)): $dir ${resume[*]}"
  "$AGRL" train "$@" --out "$dir" "${resume[@]}" >> "$dir/train.log" 2>&1 &
  child=$!
  while :; do  # a trapped signal ends wait early; wait again for agrl
    wait "$child"
    rc=$?
    kill -0 "$child" 2>/dev/null || break
  done
  child=
  if [ "$rc" -eq 0 ]; then
    printf 'wall_seconds: %s\n' $((SECONDS - start)) > "$dir/done.tmp" &&
      mv "$dir/done.tmp" "$dir/done"
    echo "agrl-runs $task: done"
  elif [ -n "$stop_signal" ] && [ -f "$dir/checkpoints/last.h5" ]; then
    echo "agrl-runs $task: stopped by SIG$stop_signal at a checkpoint; requeueing"
    scontrol requeue "$task" || exit 1
  else
    printf 'exit_code: %s\njob: %s\nnode: %s\n' "$rc" "$task" "$(hostname)" \
      > "$dir/failed.tmp" && mv "$dir/failed.tmp" "$dir/failed"
    echo "agrl-runs $task: agrl train failed (exit $rc); see $dir/train.log"
  fi
}

case "$SLURM_ARRAY_TASK_ID" in
  0)  # task1-ours-seed3
    run @OUT@/runs/task1-ours-seed3 --task @DATA@/tasks/task1.yaml --env point --preset fast --reward fsa --seed 3 --steps 3000 ;;
  1)  # task1-ours-seed4
    run @OUT@/runs/task1-ours-seed4 --task @DATA@/tasks/task1.yaml --env point --preset fast --reward fsa --seed 4 --steps 3000 ;;
  2)  # task1-ours-no-crm-seed3
    run @OUT@/runs/task1-ours-no-crm-seed3 --task @DATA@/tasks/task1.yaml --env point --preset fast --reward fsa --seed 3 --steps 3000 --config @OUT@/runs/task1-ours-no-crm-seed3/method.yaml ;;
  3)  # task1-ours-no-crm-seed4
    run @OUT@/runs/task1-ours-no-crm-seed4 --task @DATA@/tasks/task1.yaml --env point --preset fast --reward fsa --seed 4 --steps 3000 --config @OUT@/runs/task1-ours-no-crm-seed4/method.yaml ;;
  *) echo "agrl-runs: no run for array index $SLURM_ARRAY_TASK_ID" >&2; exit 1 ;;
esac
