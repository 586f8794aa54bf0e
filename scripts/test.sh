#!/usr/bin/env bash
# The test command: install the Debian packages if missing, configure
# (Release), build with -j2 and run every test with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd "${BUILD_DIR:-build}"
ctest -j2 --output-on-failure --timeout 600
