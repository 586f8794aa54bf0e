#!/usr/bin/env bash
# The main job: install what is missing, build, then reproduce the paper's
# comparison with `agrl experiment --preset quick` (both tasks, ours and the
# shaped reward, each with and without demonstrations, on the arm) and say
# where the videos, figures and report are. About 10 minutes on 2 cores.
# Rerunning it skips what is done (--resume); `rm -rf out/experiment`
# starts over.
set -euo pipefail
cd "$(dirname "$0")/.."
TARGETS=agrl bash scripts/build.sh  # the tests and benchmarks are the test command's
out=${OUT:-out}
mkdir -p "$out"
agrl=build/app/agrl
task=assets/tasks/task1.yaml
formula=$(sed -n 's/^formula: *//p' "$task")
echo
echo "== the task: $formula"
"$agrl" fsa "$formula" --predicates "$task" --png "$out/task1_automaton.png"
echo
echo "== agrl experiment --preset quick --out $out/experiment"
"$agrl" experiment --preset quick --jobs 2 --out "$out/experiment" --resume
echo
echo "videos:  $out/experiment/videos/ (one annotated evaluation video per task and method, filmstrips)"
echo "figures: $out/experiment/figures/learning_curves.png, success_rate.png (.svg, .csv, .gp beside them)"
echo "table:   $out/experiment/table_steps.md"
echo "report:  $out/experiment/report.md"
