#!/usr/bin/env bash
# Scale-out and latency-under-load figures of docs/benchmarks.md ("Load and scale-out"), from one
# run each, with aquavis-load against real servers on loopback:
#   throughput   the replan scenario in a closed loop (2 calls in flight per worker): 1 server with
#                1 worker, 1 server with 2 workers, 2 servers (1 worker each) behind the client's
#                round robin, the same 2 behind HAProxy configured as the compose stack's balancer
#   overload     2 workers, the overload scenario (open loop at 2 x the calibrated capacity)
#   load70       2 workers, the replan scenario at 0.7 x the calibrated capacity
#   soak         2 workers, 10,000 replan plans at 0.7 x capacity, server and workers sampled
#
#   tools/load/scale_out.sh BUILD_DIR [throughput,overload,load70,soak] [SECONDS] [REPS]
# SECONDS: the measured phase of each throughput run (default 30; the open-loop runs take 2x);
# REPS: repetitions of each throughput setup (default 3).
# Reports (JSON) and pictures are kept under BUILD_DIR/load-figures/.
set -euo pipefail
build=${1:?usage: scale_out.sh BUILD_DIR [SECTIONS] [SECONDS]}
sections=${2:-throughput,overload,load70}
seconds=${3:-30}
reps=${4:-3}
here=$(cd "$(dirname "$0")" && pwd)
out=$build/load-figures
mkdir -p "$out"
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
load=$build/tools/load/aquavis-load

start_server() {  # NAME WORKERS [QUEUE]: sets $NAME to the address, ${NAME}_pid to the pid
  local queue=()
  [[ -n ${3:-} ]] && queue=(--queue "$3")
  "$build/server/aquavis-server" --listen 127.0.0.1:0 --metrics-address 127.0.0.1:0 \
    --workers "$2" "${queue[@]}" --port-file "$work/$1.ports" >/dev/null 2>"$work/$1.log" &
  pids+=($!)
  printf -v "${1}_pid" '%s' "$!"
  for _ in $(seq 150); do
    "$build/client/aquavis-probe" --port-file "$work/$1.ports" --quiet && break
    sleep 0.2
  done
  printf -v "$1" '127.0.0.1:%s' "$(awk '/grpc_port/{print $2}' "$work/$1.ports")"
}
stop_servers() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  pids=()
}
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }

# HAProxy with the compose stack's template and server lines (deploy/compose/entrypoint-haproxy.sh).
start_haproxy() {  # UPSTREAM... : sets $balancer
  local port servers="" i=0
  port=$(free_port)
  for u in "$@"; do
    i=$((i + 1))
    servers="$servers  server aquavis-$i $u proto h2 check inter 500ms fall 2 rise 2\n"
  done
  sed -e "s/@LISTEN@/127.0.0.1:$port/" -e "s/@SERVERS@/$servers/" -e '/^resolvers/,/^  hold/d' \
    "$here/../../deploy/compose/haproxy.cfg.template" >"$work/haproxy.cfg"
  haproxy -W -db -f "$work/haproxy.cfg" 2>"$work/haproxy.log" &
  pids+=($!)
  balancer=127.0.0.1:$port
  sleep 1.5  # two health checks
}

closed() {  # REPORT CONCURRENCY SERVER... (sampling $sample_pids)
  local report=$1 conc=$2
  shift 2
  local targets=()
  for s in "$@"; do targets+=(--server "$s"); done
  local samples=()
  for p in $sample_pids; do samples+=(--sample-pid "$p"); done
  "$load" --quiet "${targets[@]}" --scenario replan --concurrency "$conc" --warmup 3 \
    --duration "$seconds" "${samples[@]}" --json "$out/$report.json" >/dev/null
}

# Throughput: each setup REPS times, the setups in turn within each repetition (so that a slow
# spell of this shared machine hits all of them), ratios to 1 worker paired by repetition.
if [[ $sections == *throughput* ]]; then
  for rep in $(seq "$reps"); do
    start_server one 1
    sample_pids="$one_pid" closed "w1_$rep" 2 "$one"
    stop_servers
    start_server two 2
    sample_pids="$two_pid" closed "w2_$rep" 4 "$two"
    stop_servers
    start_server a 1
    start_server b 1
    sample_pids="$a_pid $b_pid" closed "rr_$rep" 4 "$a" "$b"
    start_haproxy "$a" "$b"
    sample_pids="$a_pid $b_pid" closed "lb_$rep" 4 "$balancer"
    stop_servers
  done
  echo "### Throughput: the replan scenario, closed loop (2 calls in flight per worker), $reps x $seconds s per setup"
  echo
  /usr/bin/python3 - "$out" "$reps" <<'PY'
import json, math, statistics as st, sys
out, reps = sys.argv[1], int(sys.argv[2])
def load(cfg): return [json.load(open("%s/%s_%d.json" % (out, cfg, i))) for i in range(1, reps + 1)]
def ms(x): return "%.0f" % (1e3 * x)
def mean_se(v):
    m = st.mean(v)
    return m, (st.stdev(v) / math.sqrt(len(v)) if len(v) > 1 else float("nan"))
base = load("w1")
print("| setup | OK/s (mean +- SE) | ratio to 1 worker (paired) | p50 ms | p99 ms | server CPU ms/call | aquavis-load CPU ms/call | refused |")
print("|---|---:|---:|---:|---:|---:|---:|---:|")
for cfg, label in [("w1", "1 server, 1 worker"), ("w2", "1 server, 2 workers"),
                   ("rr", "2 servers x 1 worker, client round robin"),
                   ("lb", "2 servers x 1 worker, HAProxy (the compose balancer's config)")]:
    rs = load(cfg)
    q, qse = mean_se([r["ok_qps"] for r in rs])
    ratio, rse = mean_se([r["ok_qps"] / b["ok_qps"] for r, b in zip(rs, base)])
    refused = sum(r["codes"].get("RESOURCE_EXHAUSTED", 0) for r in rs)
    calls = sum(r["calls"] for r in rs)
    print("| %s | %.2f +- %.2f | %.3f +- %.3f | %s | %s | %.0f | %.1f | %d of %d |" % (
        label, q, qse, ratio, rse, ms(st.median(r["latency"]["p50"] for r in rs)),
        ms(st.median(r["latency"]["p99"] for r in rs)), 1e3 * st.mean(r["cpu_per_call"] for r in rs),
        1e3 * st.mean(r["client_cpu_per_call"] for r in rs), refused, calls))
PY
  echo
fi

if [[ $sections == *overload* ]]; then
  start_server two 2
  "$load" --quiet --server "$two" --scenario overload --calibration 10 \
    --duration "$((2 * seconds))" --json "$out/overload.json" --svg "$out/overload" >/dev/null
  stop_servers
  echo "### Overload: 2 workers, the replan call at 2 x the calibrated capacity (open loop)"
  echo
  /usr/bin/python3 - "$out/overload.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
print("capacity %.2f/s, offered %.2f/s, %d calls in %.1f s\n" % (r["capacity"], r["rate"], r["calls"], r["seconds"]))
print("| status | calls | p50 ms | p90 ms | p99 ms | p99.9 ms | max ms |\n|---|---:|---:|---:|---:|---:|---:|")
for code, l in sorted(r["latency_by_code"].items()):
    print("| %s | %d | %.2f | %.2f | %.2f | %.2f | %.2f |" % (code, l["count"], 1e3*l["p50"], 1e3*l["p90"], 1e3*l["p99"], 1e3*l["p999"], 1e3*l["max"]))
print("\nOK answers per second: %.2f (the capacity, held under 2 x overload)" % r["ok_qps"])
PY
  echo
fi

load70() {  # QUEUE (empty: the default, 2 x workers)
  start_server two 2 "$1"
  "$load" --quiet --server "$two" --scenario replan --load 0.7 --calibration 10 \
    --duration "$((2 * seconds))" --json "$out/load70q$1.json" --svg "$out/load70q$1" >/dev/null
  stop_servers
  /usr/bin/python3 - "$out/load70q$1.json" "${1:-4 (default)}" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
l = r["latency"]
print("| %s | %.2f | %.2f | %d | %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.2f | %.1f |" % (
    sys.argv[2], r["capacity"], r["rate"], r["calls"], r["codes"], 1e3*l["p50"], 1e3*l["p90"],
    1e3*l["p99"], 1e3*l["p999"], 1e3*l["max"], l["p99"]/l["p50"], 1e3*r["server"]["queued"]["p99"]))
PY
}
if [[ $sections == *load70* ]]; then
  echo "### 70 % load: 2 workers, the replan call at 0.7 x the calibrated capacity (Poisson, open loop)"
  echo
  echo "| queue | capacity/s | offered/s | calls | status | p50 ms | p90 ms | p99 ms | p99.9 ms | max ms | p99 / p50 | server queued p99 ms |"
  echo "|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|"
  load70 ""
  load70 32
  echo
fi

if [[ $sections == *soak* ]]; then
  start_server two 2 32  # a queue deep enough for Poisson bursts at 70 % (docs/benchmarks.md)
  "$load" --quiet --server "$two" --scenario replan --load 0.7 --calibration 10 \
    --requests 10000 --sample-pid "$two_pid" --sample-interval 5 --rss-window 1000 \
    --json "$out/soak.json" --svg "$out/soak" >/dev/null
  stop_servers
  echo "### Soak: 10,000 replan plans at 0.7 x capacity, 2 workers, queue 32"
  echo
  /usr/bin/python3 - "$out/soak.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
l = r["latency"]
print("offered %.2f/s for %.0f s; status %s; p50 %.1f ms, p99 %.1f ms, max %.1f ms\n" % (
    r["rate"], r["seconds"], r["codes"], 1e3*l["p50"], 1e3*l["p99"], 1e3*l["max"]))
print("| process | samples | RSS, first 1,000 plans, MB | RSS, last 1,000, MB | growth | max MB | CPU s |")
print("|---|---:|---:|---:|---:|---:|---:|")
for p in r["processes"]:
    print("| %s %d | %d | %.1f | %.1f | %+.1f %% | %.1f | %.0f |" % (p["role"], p["pid"], p["samples"],
          p["rss_first_kb"]/1024, p["rss_last_kb"]/1024, 100*p["rss_growth"], p["rss_max_kb"]/1024, p["cpu_seconds"]))
PY
  echo
fi
