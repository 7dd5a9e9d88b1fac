#!/usr/bin/env bash
# The sensitivity batch of aquavis-experiments on one server and fanned out across two (one
# worker each), side by side: identical result files, and the wall time of each.
#   tools/load/fanout.sh BUILD_DIR [SETS]
set -euo pipefail
build=${1:?usage: fanout.sh BUILD_DIR [SETS]}
sets=${2:-10}
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; rm -rf "$work"' EXIT
start_server() {  # name; sets the variable of that name to the address
  "$build/server/aquavis-server" --listen 127.0.0.1:0 --metrics-address 127.0.0.1:0 --workers 1 \
    --port-file "$work/$1.ports" >/dev/null 2>"$work/$1.log" &
  pids+=($!)
  for _ in $(seq 100); do
    "$build/client/aquavis-probe" --port-file "$work/$1.ports" --quiet && break
    sleep 0.2
  done
  printf -v "$1" '127.0.0.1:%s' "$(awk '/grpc_port/{print $2}' "$work/$1.ports")"
}
start_server a
start_server b
run() {  # out-dir, servers... -> seconds
  local out=$1
  shift
  local t0 t1
  t0=$(date +%s.%N)
  "$build/sim/aquavis-experiments" --part sensitivity --sets "$sets" --out "$out" "$@" >/dev/null 2>&1
  t1=$(date +%s.%N)
  printf "%.2f" "$(echo "$t1 - $t0" | bc)"
}
one=$(run "$work/one" --server "$a")
two=$(run "$work/two" --server "$a" --server "$b")
same=identical
cmp -s "$work/one/experiments/sensitivity_runs.csv" "$work/two/experiments/sensitivity_runs.csv" || same=DIFFERENT
cmp -s "$work/one/experiments.md" "$work/two/experiments.md" || same="$same (experiments.md DIFFERENT)"
echo "| servers | plans | seconds | speed-up | result files |"
echo "|---:|---:|---:|---:|---|"
plans=$((5 * sets))
echo "| 1 | $plans | $one | 1.00 | |"
echo "| 2 | $plans | $two | $(echo "scale=2; $one / $two" | bc) | $same |"
