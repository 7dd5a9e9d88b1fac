#!/usr/bin/env bash
# clang-format check and clang-tidy over the project's own sources. Needs a configured build tree
# (default build/release, or pass one) for compile_commands.json. Exits non-zero on findings
# (set -e: tidy_cached.py exits 1 on a finding, after printing it).
# Usage: deploy/lint.sh [BUILD_DIR]     deploy/lint.sh --format-only   (what ctest runs)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
files=$(git ls-files '*.h' '*.cc')
clang-format --dry-run --Werror $files
if [ "${1:-}" = "--format-only" ]; then echo "lint: clean"; exit 0; fi
build=${1:-$root/build/release}
# clang-tidy over every module's sources, as many files at once as there are cores, with a cache
# of findings keyed by what can change them (deploy/tidy_cached.py): a tree this machine has
# checked before is checked again in seconds.
/usr/bin/python3 "$root/deploy/tidy_cached.py" "$build" $(git ls-files 'planner/src/*.cc' \
    'planner/scenes/src/*.cc' 'proto/src/*.cc' 'proto/convert/src/*.cc' 'server/*.cc' \
    'client/src/*.cc' 'client/cli/*.cc' 'client/ros/*.cc' 'support/*.cc' 'sim/*.cc' 'bench/*.cc' \
    'tools/*.cc')
echo "lint: clean"
