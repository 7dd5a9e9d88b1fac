#!/usr/bin/env bash
# The include and link rules test bites: on a copy of the tree and of the link graph, each rule
# is broken once (a planted include or a planted link line) and include_rules_test.sh must fail
# with that rule's message; the untouched copy must pass. A rule that stopped biting fails here.
# Usage: include_rules_bite_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
rules=$src/tests/include_rules_test.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/tree" "$tmp/build"
(cd "$src" && cp -r planner support client server tools "$tmp/tree/")
cp "$build/link_graph.txt" "$tmp/build/link_graph.txt"
bash "$rules" "$tmp/tree" "$tmp/build" >/dev/null || { echo "bite: the untouched copy fails" >&2; exit 1; }
cp "$tmp/build/link_graph.txt" "$tmp/graph.orig"
fail=0 n=0
# bite FILE INCLUDE EXPECTED: plant `#include "INCLUDE"` in FILE (under the copy), expect EXPECTED.
bite() {
  local file=$tmp/tree/$1 out
  n=$((n + 1))
  mkdir -p "$(dirname "$file")"
  echo "#include \"$2\"" >"$file"
  if out=$(bash "$rules" "$tmp/tree" "$tmp/build" 2>&1); then
    echo "bite: $1 including $2 passed the rules" >&2; fail=1
  elif [[ $out != *"$3"* ]]; then
    echo "bite: $1 including $2 failed without '$3':"$'\n'"$out" >&2; fail=1
  fi
  rm -f "$file"
}
# link LINE EXPECTED: append a link-graph line, expect EXPECTED.
link() {
  local out
  n=$((n + 1))
  cp "$tmp/graph.orig" "$tmp/build/link_graph.txt"
  echo "$1" >>"$tmp/build/link_graph.txt"
  if out=$(bash "$rules" "$tmp/tree" "$tmp/build" 2>&1); then
    echo "bite: the link line '$1' passed the rules" >&2; fail=1
  elif [[ $out != *"$2"* ]]; then
    echo "bite: the link line '$1' failed without '$2':"$'\n'"$out" >&2; fail=1
  fi
  cp "$tmp/graph.orig" "$tmp/build/link_graph.txt"
}
bite planner/src/planning/bite.cc grpcpp/grpcpp.h "the planner includes service or client code"
bite planner/src/objectives/bite.cc aquavis/plot/figure.h "the planner includes service or client code"
bite planner/src/bite.cc aquavis/scenes/builtin_scenes.h "the planner core includes a built-in scene"
bite client/src/bite.cc aquavis/planner/pose.h "the client library includes planner code"
bite support/plot/src/bite.cc aquavis/planner/pose.h "the support floor includes another module"
bite server/bite.cc aquavis/client/client.h "the server includes client code"
bite tools/load/src/bite.cc aquavis/sim/worlds.h "the load engine includes planner or simulator code"
bite planner/src/collision/bite.cc aquavis/planner/trajectory_problem.h "a higher wing"
bite planner/src/objectives/bite.cc planning/answer_choice.h "a higher wing"
bite planner/src/bite.cc aquavis/planner/visibility.h "a higher wing"
bite planner/src/stray/bite.cc aquavis/planner/pose.h "is not a wing"
link "sim/aquavis_bite: aquavis_service" "links the server library"
link "bench/bite: aquavis_service" "links the server library"
link "planner/aquavis_bite: gRPC::grpc++" "links grpc"
link "proto/aquavis_proto_convert: aquavis_service" "links the server library"
link "support/aquavis_bite: aquavis_planner" "links aquavis_planner"
link "tools/load/aquavis_load: aquavis_client aquavis_sim_loop" "links aquavis_sim_loop"
link "tools/load/aquavis_bite: aquavis_service" "links the server library"
[[ $fail -eq 0 ]] || exit 1
echo "include rules bite: $n of $n planted violations caught"
