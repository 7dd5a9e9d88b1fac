#!/usr/bin/env bash
# clang-format check and clang-tidy over the project's own sources. Needs a configured build tree
# (default build/release, or pass one) for compile_commands.json. Exits non-zero on findings.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
cd "$root"
files=$(git ls-files '*.h' '*.cc')
clang-format --dry-run --Werror $files
out=$(clang-tidy -p "$build" --quiet $(git ls-files 'planner/src/*.cc' 'server/*.cc' 'sim/*.cc' 'bench/*.cc') 2>/dev/null |
      grep -E '^/.*(warning|error):' | grep -v '^/usr/' || true)
if [ -n "$out" ]; then echo "$out"; exit 1; fi
echo "lint: clean"
