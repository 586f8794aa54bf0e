#!/usr/bin/env bash
# The gallery of docs/scenes.md: one annotated frame of every shipped scene
# (reset seed 3, the iso view framed for the scene), made by agrl render,
# through the shipped task that names the scene (a task of "true" for a
# scene no task names). Usage: scripts/gallery.sh [AGRL] [OUT_DIR]
#   AGRL     the agrl binary (default: build/app/agrl)
#   OUT_DIR  where the PNGs go, one per scene (default: docs/gallery)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
agrl=$(realpath "${1:-$root/build/app/agrl}")
out=$(realpath -m "${2:-$root/docs/gallery}")
mkdir -p "$out"
cd "$root"  # the frames' captions name the tasks relative to the checkout
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for scene in assets/scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  task=$(grep -l "^scene: \.\./scenes/$name\.yaml" assets/tasks/*.yaml | head -n 1 || true)
  if [[ -z $task ]]; then
    task=$tmp/$name.yaml
    printf 'scene: %s\nformula: "true"\n' "$root/$scene" > "$task"
  fi
  "$agrl" render --task "$task" --seed 3 --size 720x360 --out "$out/$name.png"
done
