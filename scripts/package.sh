#!/usr/bin/env bash
# Debian packages of agrl: builds in ${BUILD_DIR:-build-package} for a stated
# instruction set (AGRL_ARCH, default x86-64-v3: AVX2 and FMA, which every
# x86-64 server since 2015 runs; not the building machine's CPU), installed
# under /usr, then `cpack -G DEB` writes into ${DIST_DIR:-dist}:
#   agrl_<version>_amd64.deb      the program and its data (share/agrl)
#   agrl-dev_<version>_amd64.deb  the libraries, headers and CMake package
# Install with `apt install ./dist/agrl_*.deb` (its Debian dependencies come
# with it).
#   AGRL_ARCH=x86-64-v4 scripts/package.sh    AVX-512 machines only
#   AGRL_ARCH=none scripts/package.sh         any x86-64 (SSE2)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
build_dir=${BUILD_DIR:-build-package}
dist_dir=$(realpath -m "${DIST_DIR:-dist}")
arch=${AGRL_ARCH:-x86-64-v3}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DAGRL_ARCH="$arch" \
  -DCMAKE_INSTALL_PREFIX=/usr -DAGRL_BUILD_TESTS=OFF -DAGRL_BUILD_BENCH=OFF \
  -DAGRL_WERROR="${WERROR:-ON}" >/dev/null
cmake --build "$build_dir" -j2
mkdir -p "$dist_dir"
(cd "$build_dir" && cpack -G DEB -B "$dist_dir" >/dev/null)
rm -rf "$dist_dir/_CPack_Packages"
echo "agrl packages for $arch:"
ls -1 "$dist_dir"/*.deb
