#!/usr/bin/env bash
# Installs the Debian 12 packages agrl needs, only those that are missing.
# Usage: scripts/deps.sh [bench] [fuzz] [format]
#   (no argument)  build + test dependencies
#   bench          also MONA and PyTorch (with OpenBLAS), the references the benchmarks run beside us
#   fuzz           also clang and its libFuzzer runtime
#   format         also clang-format (scripts/format.sh)
# Idempotent; prints nothing and takes well under a second when all is there.
set -euo pipefail

packages=(
  g++ cmake make pkg-config ccache
  libeigen3-dev        # fsa, learn: vectors, networks
  libcli11-dev         # app: the command line
  libyaml-cpp-dev      # app: task and predicate files
  libgtest-dev libgmock-dev  # tests
  libbenchmark-dev     # bench
  libbullet-dev        # sim: physics (the float64 build)
  liburdfdom-dev       # sim: URDF
  libassimp-dev        # sim: meshes (STL, OBJ, DAE, glTF)
  libhdf5-dev          # sim: demonstration files
  libosmesa6-dev       # render: offscreen OpenGL (Mesa llvmpipe)
  libopencv-dev libopencv-contrib-dev  # media: video (FFmpeg), overlays, freetype text
  libgraphviz-dev      # media: automaton layout (libgvc)
  fonts-dejavu-core    # media: DejaVu Sans
  ffmpeg               # tests: ffprobe checks the videos
  gnuplot-nox          # app: agrl experiment / plot figures (pngcairo, svg)
  libchafa-dev libglib2.0-dev  # media: frames in the terminal (chafa.pc needs glib-2.0.pc)
  slurm-wlm munge      # tests: agrl experiment --launcher slurm on a one-node cluster
  dpkg-dev             # tests: cpack -G DEB (dpkg-shlibdeps)
  pybind11-dev python3-dev python3-numpy  # python: the agrl module and its tests
)
for extra in "$@"; do
  case "$extra" in
    bench) packages+=(mona python3-torch libopenblas0-pthread libmujoco-dev) ;;  # MONA, PyTorch and MuJoCo beside us
    fuzz) packages+=(clang libclang-rt-14-dev) ;;
    format) packages+=(clang-format) ;;
    *) echo "deps.sh: unknown group '$extra' (expected: bench, fuzz, format)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
  command -v sudo >/dev/null || { echo "deps.sh: missing packages (${missing[*]}) and not root; install them or rerun as root" >&2; exit 1; }
else
  SUDO=
fi
echo "deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
# A fresh machine has no package lists; refresh them once before installing.
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
