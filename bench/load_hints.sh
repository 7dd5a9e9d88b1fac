#!/usr/bin/env bash
# The servers' load hints (the aquavis-load trailer, client/include/aquavis/client/load_balancer.h):
# aquavis-load processes against two servers on loopback that admit 1 and 7 calls (1 worker each,
# queue 0 and 6), 8 calls in flight in all: one client with 8, then two at once with 4 each (each
# sees only its own calls in flight; the hints show the other's). power_of_two with and without
# hints, round robin beside them, REPEATS runs each, alternated; per run: the calls answered and
# refused (all clients), the worst p50 and p99, and the refusals the servers counted (first
# attempts included, which the clients' fallback then sent to the other server).
# Usage: bench/load_hints.sh BUILD_DIR [REQUESTS] [REPEATS]
set -euo pipefail
build=$1 requests=${2:-300} repeats=${3:-3}
work=$(mktemp -d /tmp/aquavis-hints.XXXXXX)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true; rm -rf "$work"' EXIT
start() {  # NAME QUEUE
  "$build/server/aquavis-server" --listen 127.0.0.1:0 --metrics-address 127.0.0.1:0 --workers 1 \
    --queue "$2" --port-file "$work/$1" 2>"$work/$1.log" &
  pids+=($!)
}
start small 0; start big 6
for f in small big; do
  for _ in $(seq 200); do grep -q metrics_port "$work/$f" 2>/dev/null && break; sleep 0.1; done
done
port() { awk -v k="$2" '$1 == k {print $2}' "$work/$1"; }
refusals() {  # the capacity refusals both servers have counted
  local n=0 m
  for s in small big; do
    m=$(curl -s "http://127.0.0.1:$(port "$s" metrics_port)/metrics" |
      awk '/^aquavis_rejected_requests_total\{reason="capacity"\}/ {print $2}')
    n=$((n + ${m:-0}))
  done
  echo "$n"
}
client() {  # BALANCING HINTS CONCURRENCY REQUESTS OUT
  "$build/tools/load/aquavis-load" --server "127.0.0.1:$(port small grpc_port)" \
    --server "127.0.0.1:$(port big grpc_port)" --balancing "$1" "--$2" --scenario replan \
    --concurrency "$3" --requests "$4" --quiet >"$5" 2>&1
}
summary() {  # FILE: "OK REFUSED P50 P99"
  awk '/^  all/{p50=$6; p99=$8} /status/{ok=0; re=0;
    for (i = 2; i <= NF; i += 2) { if ($i == "OK") ok = $(i+1); if ($i == "RESOURCE_EXHAUSTED") re = $(i+1) }}
    END {print ok + 0, re + 0, p50, p99}' "$1"
}
run() {  # CLIENTS BALANCING HINTS: 8 in flight over CLIENTS clients, REQUESTS calls in all
  local n=$1 before after k ok=0 re=0 p50=0 p99=0 o r a b
  before=$(refusals)
  local waits=()
  for k in $(seq "$n"); do
    client "$2" "$3" $((8 / n)) $((requests / n)) "$work/c$k" & waits+=($!)
  done
  wait "${waits[@]}"
  after=$(refusals)
  for k in $(seq "$n"); do
    read -r o r a b <<<"$(summary "$work/c$k")"
    ok=$((ok + o)); re=$((re + r))
    p50=$(awk -v x="$p50" -v y="$a" 'BEGIN {print (y > x ? y : x)}')
    p99=$(awk -v x="$p99" -v y="$b" 'BEGIN {print (y > x ? y : x)}')
  done
  printf "%s client(s) x %s  %-13s %-14s OK %4d  refused %4d  p50 %7.1f ms  p99 %7.1f ms  server refusals %4d\n" \
    "$n" $((8 / n)) "$2" "$3" "$ok" "$re" "$p50" "$p99" $((after - before))
}
echo "servers admitting 1 and 7 (1 worker each), 8 calls in flight, $requests calls per run"
for clients in 1 2; do
  for _ in $(seq "$repeats"); do
    run "$clients" power_of_two load-hints
    run "$clients" power_of_two no-load-hints
    run "$clients" round_robin no-load-hints
  done
done
