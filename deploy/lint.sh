#!/usr/bin/env bash
# clang-format check and clang-tidy over the project's own sources. Needs a configured build tree
# (default build/release, or pass one) for compile_commands.json. Exits non-zero on findings.
# Usage: deploy/lint.sh [BUILD_DIR]     deploy/lint.sh --format-only   (what ctest runs)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
files=$(git ls-files '*.h' '*.cc')
clang-format --dry-run --Werror $files
if [ "${1:-}" = "--format-only" ]; then echo "lint: clean"; exit 0; fi
build=${1:-$root/build/release}
# clang-tidy one file per process, as many at once as there are cores.
out=$(git ls-files 'planner/src/*.cc' 'planner/scenes/src/*.cc' 'proto/src/*.cc' \
        'proto/convert/src/*.cc' 'server/*.cc' 'client/src/*.cc' 'client/cli/*.cc' \
        'support/program/src/*.cc' 'support/plot/src/*.cc' 'sim/*.cc' 'sim/src/*.cc' 'bench/*.cc' 'bench/load/*.cc' \
        'bench/load/src/*.cc' |
      xargs -P "$(nproc)" -n 1 clang-tidy -p "$build" --quiet 2>/dev/null |
      grep -E '^/.*(warning|error):' | grep -v '^/usr/' | sort -u || true)
if [ -n "$out" ]; then echo "$out"; exit 1; fi
echo "lint: clean"
