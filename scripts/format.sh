#!/usr/bin/env bash
# The format of every tracked C++ file (.clang-format: Google style, 100
# columns), by Debian 12's clang-format 14.
#   scripts/format.sh                    reformat them in place
#   scripts/format.sh --check            change nothing; list each file that differs and exit 1 (CI)
#   scripts/format.sh [--check] FILE...  the same for these files only
# For your own changes, `git clang-format` before a commit formats the
# changed lines only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh format
check=0
if [[ "${1:-}" == "--check" ]]; then
  check=1
  shift
fi
if [[ $# -gt 0 ]]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cc' '*.h')
fi
if [[ $check == 1 ]]; then
  log=$(mktemp)
  trap 'rm -f "$log"' EXIT
  if ! clang-format --dry-run -Werror --style=file:.clang-format "${files[@]}" 2> "$log"; then
    if grep -q '^[^:]*:[0-9]*:[0-9]*: error' "$log"; then
      grep -o '^[^:]*:[0-9]*:[0-9]*: error' "$log" | cut -d: -f1 | sort -u |
        sed 's/^/format.sh: differs from .clang-format: /' >&2
    else
      cat "$log" >&2  # clang-format itself failed (a file it cannot read)
    fi
    echo "format.sh: run scripts/format.sh (or git clang-format) and commit the result" >&2
    exit 1
  fi
  echo "format.sh: ${#files[@]} files match .clang-format"
  exit 0
fi
clang-format -i --style=file:.clang-format "${files[@]}"
