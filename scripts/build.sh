#!/usr/bin/env bash
# Installs what is missing, configures (Release unless BUILD_TYPE says
# otherwise) and builds agrl with -j2 into ${BUILD_DIR:-build}: every target,
# or only those TARGETS names (the main job builds just the agrl command).
#   BUILD_DIR=build-asan SANITIZE=address,undefined PYTHON=OFF scripts/build.sh
#   TARGETS=agrl scripts/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
  -DAGRL_WERROR="${WERROR:-ON}" -DAGRL_SANITIZE="${SANITIZE:-}" \
  -DAGRL_PYTHON="${PYTHON:-ON}" -DAGRL_ARCH="${AGRL_ARCH:-auto}" >/dev/null
targets=()
for t in ${TARGETS:-}; do targets+=(--target "$t"); done
cmake --build "$build_dir" -j2 "${targets[@]}"
