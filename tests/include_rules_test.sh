#!/usr/bin/env bash
# The architecture's include and link rules (docs/architecture.md), checked on the tree and on
# the configured build's link graph (cmake/link_graph.cmake writes BUILD/link_graph.txt):
#   1. no planner file (core or scenes) includes gRPC, protobuf, prometheus, the generated code,
#      the conversion library, the client or the server;
#   2. the planner core includes no built-in scene;
#   3. the client library (client/src, client/include) includes no planner, scenes or
#      conversion header;
#   4. no target of sim/ or bench/ links the server library (aquavis_service), and the planner
#      links none of gRPC, protobuf, prometheus;
#   5. the conversion library does not link the server library;
#   6. the support floor (support/) includes and links no other AquaVis module: every program may
#      stand on it;
#   7. the server includes no client header (server and client are siblings on the floor).
# Usage: include_rules_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
graph=$build/link_graph.txt
fail=0
violation() { echo "include rules: $*" >&2; fail=1; }
includes() {  # includes DIR...: every #include line under the directories, as file:line:text
  grep -rnE '^[[:space:]]*#[[:space:]]*include' "$@" --include='*.h' --include='*.cc' || true
}

cd "$src"
bad=$(includes planner | grep -E 'grpc|google/protobuf|prometheus|\.pb\.h|aquavis/(v1|convert|client|program|load|sim)/|"(convert|worker|worker_pool|framing|metrics|status_mapping|planner_service)\.h"' || true)
[[ -z $bad ]] || violation "the planner includes service or client code:"$'\n'"$bad"
bad=$(includes planner/src planner/include | grep -E 'aquavis/scenes/' || true)
[[ -z $bad ]] || violation "the planner core includes a built-in scene:"$'\n'"$bad"
bad=$(includes client/src client/include | grep -E 'aquavis/(planner|scenes|convert)/' || true)
[[ -z $bad ]] || violation "the client library includes planner code:"$'\n'"$bad"
bad=$(includes support | grep -E 'aquavis/' | grep -vE 'aquavis/(program|plot)/' || true)
[[ -z $bad ]] || violation "the support floor includes another module:"$'\n'"$bad"
bad=$(includes server | grep -E 'aquavis/client/' || true)
[[ -z $bad ]] || violation "the server includes client code:"$'\n'"$bad"

[[ -s $graph ]] || { echo "include rules: no link graph at $graph" >&2; exit 1; }
n=0
while IFS= read -r line; do
  target=${line%%:*} deps=" ${line#*:} "
  n=$((n + 1))
  case $target in
    sim/* | bench/*)
      [[ $deps != *" aquavis_service "* ]] || violation "$target links the server library" ;;
    planner/* )
      if [[ $deps =~ (grpc|protobuf|prometheus|aquavis_proto) ]]; then
        violation "$target links ${BASH_REMATCH[1]}"
      fi ;;
    proto/aquavis_proto_convert)
      [[ $deps != *" aquavis_service "* ]] || violation "$target links the server library" ;;
    support/*)
      others=$(tr ' ' '\n' <<<"$deps" | grep -E '^aquavis_' | grep -vE '^aquavis_(program|plot|warnings|revision)$' || true)
      [[ -z $others ]] || violation "$target links $(echo $others)" ;;
  esac
done <"$graph"
grep -q '^planner/aquavis_planner:' "$graph" || violation "the graph has no planner target"
grep -q '^sim/' "$graph" || violation "the graph has no sim target"
grep -q '^support/' "$graph" || violation "the graph has no support target"
[[ $fail -eq 0 ]] || exit 1
echo "include rules: hold ($n targets)"
