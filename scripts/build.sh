#!/usr/bin/env bash
# Installs what is missing, configures (Release unless BUILD_TYPE says
# otherwise) and builds agrl with -j2 into ${BUILD_DIR:-build}.
#   BUILD_DIR=build-asan SANITIZE=address,undefined scripts/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
build_dir=${BUILD_DIR:-build}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" \
  -DAGRL_WERROR="${WERROR:-ON}" -DAGRL_SANITIZE="${SANITIZE:-}" >/dev/null
cmake --build "$build_dir" -j2
