#!/usr/bin/env bash
# Functions over 80 lines in the project's non-test sources (clang-tidy's readability-function-size,
# LineThreshold 80), one line each: lines, file:line, function. Needs compile_commands.json.
# Usage: function_sizes.sh BUILD_DIR [THRESHOLD]
set -euo pipefail
root=${AQUAVIS_ROOT:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root"
build=${1:?usage: function_sizes.sh BUILD_DIR [THRESHOLD]}
limit=${2:-80}
git ls-files 'planner/src/*.cc' 'planner/scenes/src/*.cc' 'proto/src/*.cc' 'proto/convert/src/*.cc' 'server/*.cc' 'client/src/*.cc' 'client/cli/*.cc' \
    'support/program/src/*.cc' 'support/plot/src/*.cc' 'sim/*.cc' 'sim/src/*.cc' 'bench/*.cc' 'tools/load/*.cc' 'tools/load/src/*.cc' |
  xargs -P "$(nproc)" -n 1 clang-tidy -p "$build" --quiet \
    --checks='-*,readability-function-size' \
    --config="{CheckOptions: [{key: readability-function-size.LineThreshold, value: $limit}]}" \
    --header-filter="$root/(planner|proto|server|client|sim|bench)/.*" 2>/dev/null |
  awk -v root="$root/" '
    /warning: function .* exceeds recommended size/ { loc = $1; sub(/:$/, "", loc); sub(root, "", loc);
      match($0, /function .([^ ]+). exceeds/); name = substr($0, RSTART + 10, RLENGTH - 19); next }
    /note: [0-9]+ lines including/ && loc != "" { n = $3; print n, loc, name; loc = "" }' |
  sort -u | sort -rn
