#!/usr/bin/env bash
# agrl installed: `cmake --install` into a temporary prefix, which is then
# moved; no installed file may name this machine's source or build tree; the
# installed agrl runs an experiment from another directory with the source
# and build trees hidden (a mount namespace puts an empty tmpfs over them);
# AGRL_DATA_DIR is the fallback for a binary without ../share/agrl; the
# consumer project (tests/consumer) builds against the package with
# find_package(agrl) and runs; `cpack -G DEB` makes agrl and agrl-dev with
# their Debian dependencies, and the program unpacked from the .deb runs too;
# the Python module, installed and moved, imports, steps and evaluates a run
# with the data directory beside it; python3-agrl packages it.
#
#   tests/install/install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "$1")
src=$(realpath "$2")
work=$(mktemp -d /tmp/agrl-install-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
case "$work/" in "$src"/* | "$build"/*) fail "$work is inside the trees it must hide" ;; esac

# Runs "$@" in $work/elsewhere with the source and build trees out of sight
# (where a mount namespace may be made: root; else they stay visible and
# only the path check below speaks for relocation).
hidden() {
  mkdir -p "$work/elsewhere"
  if [ -z "${hide_checked:-}" ]; then
    hide_checked=1
    if unshare --mount true 2>/dev/null; then can_hide=1; else can_hide=0; fi
    [ "$can_hide" = 1 ] || echo "note: cannot make a mount namespace here; the trees stay visible"
  fi
  if [ "$can_hide" = 1 ]; then
    # The build tree first: it may be inside the source tree.
    unshare --mount bash -c 'mount -t tmpfs none "$2" && mount -t tmpfs none "$1" &&
      [ -z "$(ls -A "$1")" ] && cd "$3" && shift 3 && "$@"' _ "$src" "$build" \
      "$work/elsewhere" env -u AGRL_DATA_DIR -u AGRL_SOURCE_DIR "$@"
  else
    (cd "$work/elsewhere" && env -u AGRL_DATA_DIR -u AGRL_SOURCE_DIR "$@")
  fi
}
small=(experiment --env point --tasks 1 --methods ours --seeds 1 --steps 3000 --episodes 5)

# --- 1. Install, check, move.
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
for f in bin/agrl libexec/agrl/agrl-full lib/agrl/libagrl_codecs.so share/agrl/presets.yaml \
         share/agrl/tasks/task1.yaml share/agrl/robots/baxter_arm/baxter_arm.urdf include/agrl/fsa/automaton.h \
         include/agrl/sim/world.h lib/cmake/agrl/agrlConfig.cmake lib/libagrl_fsa.a; do
  [ -e "$work/prefix/$f" ] || fail "not installed: $f"
done
[ ! -e "$work/prefix/include/agrl/fsa/internal" ] || fail "internal headers were installed"
if grep -rlF -e "$src" -e "$build" "$work/prefix"; then
  fail "the installed files above name $src or $build"
fi
pydir=$(cd "$work/prefix" && ls -d lib/python3*/dist-packages/agrl 2>/dev/null | head -1)
[ -n "$pydir" ] && [ -e "$work/prefix/$pydir/__init__.py" ] || fail "the Python package was not installed"
ls "$work/prefix/$pydir"/_agrl*.so > /dev/null || fail "the Python module was not installed"
mv "$work/prefix" "$work/moved"

# --- 2. The installed program, moved, with the trees hidden.
hidden "$work/moved/bin/agrl" "${small[@]}" --out quick > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; fail "the installed agrl experiment"; }
[ -f "$work/elsewhere/quick/report.md" ] || fail "no report.md from the installed agrl"
grep -q "share/agrl/tasks/task1.yaml" "$work/elsewhere/quick/runs/task1-ours-seed3/config.yaml" ||
  fail "the run's task is not the installed one"

# The installed Python module, moved, with the trees hidden: it finds the
# data directory beside itself and trains nothing, but steps and evaluates.
cat > "$work/use_module.py" <<'PY'
import sys
import numpy as np
import agrl
assert agrl.__file__.startswith(sys.argv[1]), agrl.__file__
env = agrl.make("task1", render_mode="rgb_array", width=320, height=160)
obs, info = env.reset(seed=0)
obs, reward, terminated, truncated, info = env.step(np.zeros(7))
assert env.render().shape == (160, 320, 3)
policy = agrl.Policy(sys.argv[2])
print("module ok", agrl.data_dir(), policy.evaluate(episodes=2)["episodes"])
PY
hidden env PYTHONPATH="$work/moved/$(dirname "$pydir")" /usr/bin/python3 "$work/use_module.py" \
  "$work/moved" "$work/elsewhere/quick/runs/task1-ours-seed3" > "$work/module.log" 2>&1 ||
  { cat "$work/module.log"; fail "the installed Python module"; }
grep -q "module ok $work/moved/share/agrl 2" "$work/module.log" ||
  { cat "$work/module.log"; fail "the module did not use the installed data directory"; }

# --- 3. AGRL_DATA_DIR, for a binary without ../share/agrl beside it.
mkdir -p "$work/lonely/bin" "$work/lonely/libexec/agrl"
cp "$work/moved/bin/agrl" "$work/lonely/bin/agrl"
# The front alone hands train to an agrl-full it cannot find, and says so.
if hidden "$work/lonely/bin/agrl" train --show-preset fast > "$work/lonely.log" 2>&1; then
  fail "a front without agrl-full ran train"
fi
grep -q "cannot start agrl-full" "$work/lonely.log" || { cat "$work/lonely.log"; fail "no word of agrl-full"; }
hidden "$work/lonely/bin/agrl" fsa 'F red' > "$work/lonely.log" 2>&1 ||
  { cat "$work/lonely.log"; fail "the front alone did not run agrl fsa"; }
cp "$work/moved/libexec/agrl/agrl-full" "$work/lonely/libexec/agrl/agrl-full"
if hidden "$work/lonely/bin/agrl" train --show-preset fast > "$work/lonely.log" 2>&1; then
  fail "a binary without its data directory ran"
fi
grep -q "AGRL_DATA_DIR" "$work/lonely.log" || { cat "$work/lonely.log"; fail "no hint of AGRL_DATA_DIR"; }
hidden env AGRL_DATA_DIR="$work/moved/share/agrl" "$work/lonely/bin/agrl" train --show-preset fast \
  > "$work/lonely.log" 2>&1 || { cat "$work/lonely.log"; fail "AGRL_DATA_DIR was not used"; }

# --- 4. The consumer project, against the moved package.
cmake -S "$src/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/moved" \
  -DCMAKE_BUILD_TYPE=Release > "$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; fail "configuring the consumer"; }
cmake --build "$work/consumer" -j2 >> "$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; fail "building the consumer"; }
flags=$(cat "$work/consumer/CMakeFiles/consumer.dir/flags.make")
for f in $(sed -n 's/^set(agrl_ISA_FLAGS "\(.*\)")$/\1/p' "$work/moved/lib/cmake/agrl/agrlConfig.cmake" | tr ';' ' '); do
  grep -q -- "$f" <<< "$flags" || fail "the consumer was not compiled with $f"
done
hidden "$work/consumer/consumer" || fail "the consumer"

# --- 5. The .deb packages.
cpack --config "$build/CPackConfig.cmake" -B "$work/deb" > "$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/deb/agrl_*.deb)
dev=$(ls "$work"/deb/agrl-dev_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
echo "agrl Depends: $depends"
for p in libbullet libopencv libosmesa6 libhdf5 fonts-dejavu-core gnuplot-nox; do
  grep -q "$p" <<< "$depends" || fail "$deb does not depend on $p"
done
grep -q "agrl (= " <<< "$(dpkg-deb -f "$dev" Depends)" || fail "agrl-dev does not depend on agrl"
desc=$(dpkg-deb -f "$deb" Description)
grep -q "Built for the instruction set" <<< "$desc" || fail "the Description does not state the level"
[ "$(sed -n 1p <<< "$desc")" != "$(sed -n '2s/^ //p' <<< "$desc")" ] ||
  fail "the Description repeats its synopsis"
dev_files=$(dpkg-deb -c "$dev")
grep -q "cmake/agrl/agrlConfig.cmake" <<< "$dev_files" || fail "agrl-dev lacks the CMake package"
# The license, where Debian keeps it, in each package.
# (The listing is read whole first: grep -q closing the pipe early would
# kill dpkg-deb, and pipefail would call that a failure.)
for pkg in "$deb" "$dev"; do
  name=$(dpkg-deb -f "$pkg" Package)
  listing=$(dpkg-deb -c "$pkg")
  grep -q "/usr/share/doc/$name/copyright\$" <<< "$listing" ||
    fail "$pkg has no /usr/share/doc/$name/copyright"
done
grep -q "/usr/share/doc/agrl/LICENSE\$" <<< "$(dpkg-deb -c "$deb")" || fail "$deb has no LICENSE"
py=$(ls "$work"/deb/python3-agrl_*.deb)
pydeps=$(dpkg-deb -f "$py" Depends)
for p in "agrl (= " python3-numpy; do
  grep -qF "$p" <<< "$pydeps" || fail "python3-agrl does not depend on $p ($pydeps)"
done
py_files=$(dpkg-deb -c "$py")
grep -q "/usr/share/doc/python3-agrl/copyright\$" <<< "$py_files" ||
  fail "python3-agrl has no /usr/share/doc/python3-agrl/copyright"
grep -q "usr/lib/python3.*/dist-packages/agrl/_agrl" <<< "$py_files" ||
  fail "python3-agrl lacks the module"
dpkg-deb -x "$deb" "$work/root"
dpkg-deb -x "$py" "$work/root"
hidden env PYTHONPATH="$(ls -d "$work"/root/usr/lib/python3*/dist-packages)" /usr/bin/python3 -c \
  'import agrl, sys; d = agrl.data_dir(); print(d); sys.exit(0 if d.endswith("/root/usr/share/agrl") else 1)' \
  > "$work/deb-module.log" 2>&1 || { cat "$work/deb-module.log"; fail "the module from the .deb"; }
hidden "$work/root/usr/bin/agrl" "${small[@]}" --out from-deb > "$work/deb-run.log" 2>&1 ||
  { cat "$work/deb-run.log"; fail "agrl from the .deb"; }
[ -f "$work/elsewhere/from-deb/report.md" ] || fail "no report.md from the .deb's agrl"
echo "PASS"
