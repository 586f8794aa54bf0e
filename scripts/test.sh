#!/usr/bin/env bash
# The test command: install the Debian packages if missing, configure
# (Release), build with -j2 and run every test with ctest.
#   scripts/test.sh              every test (what CI runs first)
#   scripts/test.sh --sanitize   ASan + UBSan build in build-asan, then the
#                                tests labelled fast (CI's second step)
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${1:-}" == "--sanitize" ]]; then
  export BUILD_DIR=${BUILD_DIR:-build-asan}
  # The Python module's tests are not among the fast ones: not built here.
  SANITIZE=address,undefined PYTHON=OFF bash scripts/build.sh
  cd "$BUILD_DIR"
  ctest -j2 -L fast --output-on-failure --timeout 900
  exit
fi
bash scripts/build.sh
cd "${BUILD_DIR:-build}"
ctest -j2 --output-on-failure --timeout 600
