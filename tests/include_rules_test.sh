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
#   7. the server includes no client header (server and client are siblings on the floor);
#   8. the load engine (tools/load, all but its scenarios) includes no planner, scenes, simulator
#      or conversion header and links none of them: only aquavis_load_scenarios stands on the
#      simulator, and says so in its link line; no tool links the server library;
#   9. the planner's wings are layered: core types (planner/src/*.cc) < collision < objectives <
#      optimization < planning. A source or internal header in a wing includes only headers of
#      its own wing or of a lower one; a public header belongs to the wing whose source defines it
#      (planner/src/WING/NAME.cc for aquavis/planner/NAME.h), else to the core.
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
bad=$(includes planner | grep -E 'grpc|google/protobuf|prometheus|\.pb\.h|aquavis/(v1|convert|client|program|plot|load|sim)/|"(convert|worker|worker_pool|framing|metrics|status_mapping|planner_service)\.h"' || true)
[[ -z $bad ]] || violation "the planner includes service or client code:"$'\n'"$bad"
bad=$(includes planner/src planner/include | grep -E 'aquavis/scenes/' || true)
[[ -z $bad ]] || violation "the planner core includes a built-in scene:"$'\n'"$bad"
bad=$(includes client/src client/include | grep -E 'aquavis/(planner|scenes|convert)/' || true)
[[ -z $bad ]] || violation "the client library includes planner code:"$'\n'"$bad"
bad=$(includes support | grep -E 'aquavis/' | grep -vE 'aquavis/(program|plot|status|digest)/' || true)
[[ -z $bad ]] || violation "the support floor includes another module:"$'\n'"$bad"
bad=$(includes server | grep -E 'aquavis/client/' || true)
[[ -z $bad ]] || violation "the server includes client code:"$'\n'"$bad"
bad=$(includes tools/load/src tools/load/include tools/load/main.cc | grep -v '/scenarios\.\(cc\|h\):' |
      grep -E 'aquavis/(planner|scenes|sim|convert)/' || true)
[[ -z $bad ]] || violation "the load engine includes planner or simulator code:"$'\n'"$bad"

declare -A rank=([core]=0 [collision]=1 [objectives]=2 [optimization]=3 [planning]=4) owner=()
for f in planner/src/*/*.cc planner/src/*/*.h; do
  w=${f#planner/src/}; w=${w%%/*}
  [[ -n ${rank[$w]+x} ]] || { violation "$f: planner/src/$w is not a wing"; continue; }
  b=${f##*/}; owner["aquavis/planner/${b%.cc}.h"]=$w; owner["$w/$b"]=$w
done
while IFS= read -r hit; do
  file=${hit%%:*}
  [[ $hit =~ \"([^\"]+)\" ]] && inc=${BASH_REMATCH[1]}
  w=${file#planner/src/}; w=${w%%/*}
  [[ -n ${rank[$w]+x} ]] || w=core
  o=${owner[$inc]:-core}
  ((rank[$o] <= rank[$w])) || violation "$file ($w) includes $inc ($o): a higher wing"
done < <(includes planner/src | grep '"')

[[ -s $graph ]] || { echo "include rules: no link graph at $graph" >&2; exit 1; }
n=0
while IFS= read -r line; do
  target=${line%%:*} deps=" ${line#*:} "
  n=$((n + 1))
  case $target in
    tools/load/aquavis_load)
      if [[ $deps =~ (aquavis_planner|aquavis_scenes|aquavis_sim[a-z_]*|aquavis_proto_convert) ]]; then
        violation "$target links ${BASH_REMATCH[1]}"
      fi
      [[ $deps != *" aquavis_service "* ]] || violation "$target links the server library" ;;
    sim/* | bench/* | tools/*)
      [[ $deps != *" aquavis_service "* ]] || violation "$target links the server library" ;;
    planner/* )
      if [[ $deps =~ (grpc|protobuf|prometheus|aquavis_proto) ]]; then
        violation "$target links ${BASH_REMATCH[1]}"
      fi ;;
    proto/aquavis_proto_convert)
      [[ $deps != *" aquavis_service "* ]] || violation "$target links the server library" ;;
    support/*)
      others=$(tr ' ' '\n' <<<"$deps" | grep -E '^aquavis_' | grep -vE '^aquavis_(program|plot|status|digest|warnings|revision)$' || true)
      [[ -z $others ]] || violation "$target links $(echo $others)" ;;
  esac
done <"$graph"
grep -q '^planner/aquavis_planner:' "$graph" || violation "the graph has no planner target"
grep -q '^sim/' "$graph" || violation "the graph has no sim target"
grep -q '^support/' "$graph" || violation "the graph has no support target"
grep -q '^tools/load/aquavis_load:' "$graph" || violation "the graph has no load engine target"
[[ $fail -eq 0 ]] || exit 1
echo "include rules: hold ($n targets)"
