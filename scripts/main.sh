#!/usr/bin/env bash
# The main job: install, build, then run agrl on the paper's task 1 and
# write what it produced to ${OUT:-out}/: the task's automaton, its robustness
# on a trace, 50 scripted demonstrations on the arm. (Later issues replace the
# run with training, videos and figures.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${OUT:-out}
mkdir -p "$out"
task=assets/tasks/task1.yaml
formula=$(sed -n 's/^formula: *//p' "$task")
agrl=build/app/agrl
echo
echo "== agrl fsa '$formula' --predicates $task"
"$agrl" fsa "$formula" --predicates "$task" --dot "$out/task1_automaton.dot"
"$agrl" fsa "$formula" --predicates "$task" --json > "$out/task1_automaton.json.tmp"
mv "$out/task1_automaton.json.tmp" "$out/task1_automaton.json"
cat > "$out/task1_trace.csv.tmp" <<'CSV'
dist_red,dist_green,dist_blue
0.40,0.50,0.60
0.03,0.45,0.50
0.20,0.04,0.30
0.35,0.20,0.02
CSV
mv "$out/task1_trace.csv.tmp" "$out/task1_trace.csv"
echo
echo "== agrl robustness on a hand-made trace that visits red, green, blue"
"$agrl" robustness "$formula" --predicates "$task" --trace "$out/task1_trace.csv"
echo
echo "== agrl demos generate: 50 scripted demonstrations of task 1 on the arm"
"$agrl" demos generate --task "$task" --n 50 --out "$out/task1_demos.h5" --seed 1
"$agrl" demos info "$out/task1_demos.h5"
"$agrl" rollout --task "$task" --policy random --seed 1 --csv "$out/task1_random_rollout.csv"
echo
echo "== agrl replay / filmstrip: annotated video of demonstration 0"
"$agrl" replay "$out/task1_demos.h5" --demo 0 --out "$out/task1_demo0.mp4"
"$agrl" filmstrip "$out/task1_demos.h5" --demo 0 --out "$out/task1_demo0_filmstrip.png"
"$agrl" fsa "$formula" --predicates "$task" --png "$out/task1_automaton.png" > /dev/null
echo
echo "wrote $out/task1_automaton.dot, $out/task1_automaton.json, $out/task1_trace.csv,"
echo "      $out/task1_demos.h5, $out/task1_random_rollout.csv,"
echo "      $out/task1_demo0.mp4, $out/task1_demo0_filmstrip.png, $out/task1_automaton.png"
