#!/usr/bin/env bash
# clang-format check and clang-tidy over the project's own sources. Needs a configured build tree
# (default build/release, or pass one) for compile_commands.json. Exits non-zero on findings.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
cd "$root"
files=$(git ls-files '*.h' '*.cc')
clang-format --dry-run --Werror $files
# clang-tidy one file per process, as many at once as there are cores.
out=$(git ls-files 'planner/src/*.cc' 'proto/src/*.cc' 'server/*.cc' 'client/src/*.cc' \
        'client/cli/*.cc' 'sim/*.cc' 'sim/src/*.cc' 'bench/*.cc' |
      xargs -P "$(nproc)" -n 1 clang-tidy -p "$build" --quiet 2>/dev/null |
      grep -E '^/.*(warning|error):' | grep -v '^/usr/' | sort -u || true)
if [ -n "$out" ]; then echo "$out"; exit 1; fi
echo "lint: clean"
