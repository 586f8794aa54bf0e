#!/usr/bin/env bash
# `agrl experiment --launcher slurm` against a real Slurm: a one-node cluster
# on localhost (scripts/slurm_cluster.sh: slurmctld, slurmd and munged with
# a generated slurm.conf and a munge key of their own), a small point-world
# experiment submitted through sbatch, one array task stopped with
# `scancel --batch --signal=TERM` and requeued, the report checked, and
# every final checkpoint compared byte for byte with the same experiment run
# by the local launcher. Then a run that fails: the aggregate still writes
# the report and lists it.
#
#   tests/slurm/slurm_test.sh AGRL SOURCE_DIR
# Exit 77 (skipped) only where Slurm is not installed and cannot be (not root).
set -euo pipefail
agrl=$(realpath "$1")
src=$(realpath "$2")

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIP: slurm-wlm and munge are not installed (scripts/deps.sh installs them as root)"
    exit 77
  fi
  echo "slurm_test: slurm-wlm and munge are missing: run scripts/deps.sh" >&2
  exit 1
fi

work=$(mktemp -d /tmp/agrl-slurm-test.XXXXXX)
cleanup() {
  bash "$src/scripts/slurm_cluster.sh" stop "$work/cluster" || true
  if [ "${KEEP:-0}" = 1 ]; then echo "kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$work"/exp/slurm/logs/*.out "$work"/cluster/log/slurmctld.log; do
    [ -f "$f" ] && { echo "--- $f" >&2; tail -n 15 "$f" >&2; }
  done
  exit 1
}
# wait_for SECONDS DESCRIPTION COMMAND...: polls COMMAND until it succeeds.
wait_for() {
  local limit=$1 what=$2
  shift 2
  local end=$((SECONDS + limit))
  until "$@"; do
    [ $SECONDS -lt $end ] || fail "waited ${limit} s for $what"
    sleep 0.2
  done
}
queue_empty() { [ -z "$(squeue --noheader --format %i)" ]; }

eval "$(bash "$src/scripts/slurm_cluster.sh" start "$work/cluster")"
export SLURM_CONF
cd "$work"
options=(--env point --tasks 1 --methods ours --seeds 2 --steps 30000 --episodes 5)

# --- 1. Submit; stop seed 3 with SIGTERM once it has a checkpoint; requeue.
"$agrl" experiment --launcher slurm "${options[@]}" --out exp > submit.txt 2>&1 ||
  { cat submit.txt; fail "agrl experiment --launcher slurm"; }
cat submit.txt
array=$(sed -n 's/.*submitted job array \([0-9]*\).*/\1/p' submit.txt)
aggregate=$(sed -n 's/.*submitted job \([0-9]*\) (the aggregate.*/\1/p' submit.txt)
[ -n "$array" ] && [ -n "$aggregate" ] || fail "no job ids in the output"
[ -f exp/slurm/submitted.yaml ] || fail "no slurm/submitted.yaml"
run0=exp/runs/task1-ours-seed3
wait_for 120 "the first checkpoint of seed 3" test -f "$run0/checkpoints/last.h5"
scancel --batch --signal=TERM "${array}_0"
wait_for 60 "seed 3 to stop and requeue itself" \
  grep -q "stopped by SIGTERM at a checkpoint; requeueing" "exp/slurm/logs/runs-${array}_0.out"
grep -q "interrupted at" "$run0/train.log" || fail "agrl train did not report the interruption"
[ ! -f "$run0/done" ] || fail "seed 3 finished before the signal reached it"
# Slurm holds a requeued job back for two minutes; the test waits 15 s
# only. Not less: slurmd refuses a job whose credential is from the same
# moment as the revocation of its previous attempt's ("Job credential
# revoked"), and the task then fails.
wait_for 30 "the requeued task to be pending" \
  bash -c "[ \"\$(squeue --noheader --array --jobs ${array}_0 --format %T)\" = PENDING ]"
scontrol update JobId="${array}_0" StartTime=now+15
"$agrl" experiment --out exp --resume > status.txt 2>&1 || { cat status.txt; fail "status"; }
cat status.txt
grep -q "task1-ours-seed3" status.txt || fail "the status does not list seed 3"
grep -Eq "aggregate +queued" status.txt || fail "the status does not show the aggregate waiting"

# --- 2. The aggregate runs after the array; the report covers both runs.
wait_for 300 "the runs and the aggregate to leave the queue" queue_empty
[ -f exp/report.md ] || fail "no report.md"
for s in 3 4; do
  grep -q "^| task1-ours-seed$s | [0-9]* % |" exp/report.md || fail "report.md lacks seed $s"
done
grep -q "attempt 2" "exp/slurm/logs/runs-${array}_0.out" || fail "seed 3 ran once only"
grep -q "resuming" "$run0/train.log" || fail "the second attempt did not resume"
"$agrl" experiment --out exp --resume > status.txt 2>&1 || { cat status.txt; fail "status"; }
cat status.txt
grep -q "^2 done$" status.txt || fail "the status after the end is not '2 done'"

# --- 3. The local launcher, uninterrupted: the same bytes.
"$agrl" experiment "${options[@]}" --out local > local.txt 2>&1 || { cat local.txt; fail "local"; }
for s in 3 4; do
  cmp "exp/runs/task1-ours-seed$s/checkpoints/final.h5" \
      "local/runs/task1-ours-seed$s/checkpoints/final.h5" ||
    fail "seed $s: the final checkpoint under Slurm differs from the local run's"
done
cmp exp/table_steps.md local/table_steps.md || fail "the tables differ"

# --- 4. A run that fails: the aggregate still reports the others.
"$agrl" experiment --launcher slurm --env point --tasks 1 --methods ours-no-crm --seeds 2 \
  --steps 3000 --episodes 5 --sbatch-args "--hold" --out bad > submit2.txt 2>&1 ||
  { cat submit2.txt; fail "the second submission"; }
array2=$(sed -n 's/.*submitted job array \([0-9]*\).*/\1/p' submit2.txt)
aggregate2=$(sed -n 's/.*submitted job \([0-9]*\) (the aggregate.*/\1/p' submit2.txt)
echo "reward: {" > bad/runs/task1-ours-no-crm-seed4/method.yaml  # its --config is now bad YAML
scontrol release "$array2" "$aggregate2"  # --hold held both
wait_for 300 "the second experiment to leave the queue" queue_empty
[ -f bad/runs/task1-ours-no-crm-seed4/failed ] || fail "the failed run left no 'failed' record"
grep -q "1 of the 2 runs did not finish" bad/report.md || fail "the report does not list the failure"
grep -q "^| task1-ours-no-crm-seed3 | [0-9]* % |" bad/report.md || fail "the report lacks seed 3"
"$agrl" experiment --out bad --resume > status2.txt 2>&1 || true
cat status2.txt
grep -Eq "task1-ours-no-crm-seed4 +failed" status2.txt || fail "the status does not show the failure"

# --- 5. Fixed, resubmitted: only the failed run goes to the queue again.
echo "crm: false" > bad/runs/task1-ours-no-crm-seed4/method.yaml
"$agrl" experiment --out bad --resume --launcher slurm > submit3.txt 2>&1 ||
  { cat submit3.txt; fail "the resubmission"; }
cat submit3.txt
grep -q "(1 runs:" submit3.txt || fail "the resubmission did not submit exactly the failed run"
wait_for 300 "the resubmitted run to leave the queue" queue_empty
"$agrl" experiment --out bad --resume > status3.txt 2>&1 || { cat status3.txt; fail "status"; }
grep -q "^2 done$" status3.txt || { cat status3.txt; fail "not 2 done after the resubmission"; }
! grep -q "did not finish" bad/report.md || fail "the new report still lists the failure"

# --- 6. Resubmitted while runs are still queued: nothing is submitted twice,
# and the new aggregate waits for every queued run.
"$agrl" experiment --launcher slurm "${options[@]}" --sbatch-args "--hold" --out held \
  > submit4.txt 2>&1 || { cat submit4.txt; fail "the held submission"; }
array4=$(sed -n 's/.*submitted job array \([0-9]*\).*/\1/p' submit4.txt)
"$agrl" experiment --out held --resume --launcher slurm > submit5.txt 2>&1 ||
  { cat submit5.txt; fail "the resubmission of queued runs"; }
cat submit5.txt
grep -q "no runs submitted" submit5.txt || fail "queued runs were submitted again"
aggregate5=$(sed -n 's/.*submitted job \([0-9]*\) (the aggregate.*/\1/p' submit5.txt)
dependency=$(scontrol show job "$aggregate5" | grep -o "Dependency=[^ ]*")
echo "$dependency"
for k in 0 1; do
  grep -q "${array4}_$k" <<< "$dependency" || fail "the new aggregate does not wait for ${array4}_$k"
done
scancel "$array4" "$aggregate5" $(sed -n 's/.*submitted job \([0-9]*\) (the aggregate.*/\1/p' submit4.txt)
echo "PASS"
