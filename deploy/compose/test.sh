#!/usr/bin/env bash
# deploy/compose.yaml up on loopback with podman-compose, checked:
#   * plans through the balancer land on every replica (per-replica request counters);
#   * a replica killed mid-run loses no call (the client retries UNAVAILABLE on the next server);
#   * Prometheus's HTTP API returns aquavis_ series for every replica.
# Free ports are picked for every service. Prints "compose: PASSED ..." or fails;
# "compose: SKIPPED: <reason>" only where podman cannot run.
# Usage: deploy/compose/test.sh --prebuilt BUILD_DIR     (the image around BUILD_DIR's binaries)
#        deploy/compose/test.sh --image TAG --tools BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
prebuilt="" image="" tools=""
while [ $# -gt 0 ]; do
  case $1 in
    --prebuilt) prebuilt=$(cd "$2" && pwd); shift 2 ;;
    --image) image=$2; shift 2 ;;
    --tools) tools=$(cd "$2" && pwd); shift 2 ;;
    *) echo "compose: $1: unknown flag" >&2; exit 2 ;;
  esac
done
tools=${tools:-$prebuilt}
export CONTAINERS_CONF=$root/deploy/container/containers.conf
for tool in podman podman-compose debootstrap; do
  if ! command -v $tool >/dev/null; then
    [ "$(id -u)" = 0 ] || { echo "compose: SKIPPED: $tool missing and not root"; exit 0; }
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends $tool runc >/dev/null
  fi
done
podman info >/dev/null 2>&1 || { echo "compose: SKIPPED: podman cannot run here"; exit 0; }
if [ -n "$prebuilt" ]; then
  image=localhost/aquavis-server:compose-test
  "$root/deploy/container/build-image.sh" --prebuilt "$prebuilt" "$image" | sed 's/^/compose: /'
fi

work=$(mktemp -d /tmp/aquavis-compose.XXXXXX)
project=aquavis-test-$$
compose() {
  podman-compose -p "$project" -f "$root/deploy/compose.yaml" "$@" >>"$work/compose.log" 2>&1
}
cleanup() {
  compose down -t 2 || true
  rm -rf "$work"
}
trap cleanup EXIT

read -r p1 p2 m1 m2 bal prom < <(/usr/bin/python3 -c '
import socket
socks = [socket.socket() for _ in range(6)]
for s in socks: s.bind(("127.0.0.1", 0))
print(*[s.getsockname()[1] for s in socks])')
export AQUAVIS_IMAGE=$image AQUAVIS_BASE_IMAGE=localhost/debian-minbase:bookworm
export AQUAVIS_PORT_1=$p1 AQUAVIS_PORT_2=$p2 AQUAVIS_METRICS_PORT_1=$m1 AQUAVIS_METRICS_PORT_2=$m2
export AQUAVIS_BALANCER_PORT=$bal AQUAVIS_PROMETHEUS_PORT=$prom AQUAVIS_WORKERS=1
compose build || { tail -20 "$work/compose.log"; echo "compose: FAILED: build"; exit 1; }
compose up -d || { tail -20 "$work/compose.log"; echo "compose: FAILED: up"; exit 1; }

metric() {  # metric PORT NAME_WITH_LABELS: the sample's value, 0 if absent
  /usr/bin/python3 - "$1" "$2" <<'PY'
import sys, urllib.request
try:
    text = urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/metrics", timeout=5).read().decode()
except OSError:
    print(-1); sys.exit()
for line in text.splitlines():
    if line.startswith(sys.argv[2] + " "):
        print(int(float(line.split()[-1]))); break
else:
    print(0)
PY
}
for _ in $(seq 1 300); do
  if "$tools/client/aquavis-probe" --quiet --server "127.0.0.1:$p1" &&
     "$tools/client/aquavis-probe" --quiet --server "127.0.0.1:$p2" &&
     "$tools/client/aquavis-probe" --quiet --server "127.0.0.1:$bal"; then break; fi
  sleep 0.2
done
"$tools/client/aquavis-probe" --server "127.0.0.1:$bal" >/dev/null ||
  { tail -20 "$work/compose.log"; podman ps -a; echo "compose: FAILED: the stack is not SERVING"; exit 1; }
echo "compose: up: replicas on $p1 and $p2, balancer on $bal, Prometheus on $prom"

# ---- every replica gets calls through one balancer address (one client connection per CLI call,
# so this alone does not tell per-call from per-connection; the follow-up batch below does) -------
"$tools/sim/aquavis-scene" pillars --out "$work/pillars.json"
ok='aquavis_requests_total{code="OK",method="Plan"}'
calls=20
for _ in $(seq 1 $calls); do
  "$tools/client/aquavis" plan --server "127.0.0.1:$bal" --request "$work/pillars.json" \
    --out /dev/null 2>>"$work/plans.log"
done
c1=$(metric "$m1" "$ok") c2=$(metric "$m2" "$ok")
[ $((c1 + c2)) = $calls ] || { echo "compose: FAILED: $c1 + $c2 plans counted, not $calls"; exit 1; }
[ "$c1" -gt 0 ] && [ "$c2" -gt 0 ] || { echo "compose: FAILED: one replica got every call ($c1, $c2)"; exit 1; }
echo "compose: $calls plans through the balancer: $c1 on replica 1, $c2 on replica 2"

# ---- per call, not per connection: one client, one channel (aquavis follow replans 10 times) ----
/usr/bin/python3 -c '
for i in range(10):
    print("{\"t\": %d, \"position\": [%.1f, 0, 0]}" % (3 * i, 0.1 * i))' >"$work/replay.jsonl"
b1=$(metric "$m1" "$ok") b2=$(metric "$m2" "$ok")
"$tools/client/aquavis" follow --server "127.0.0.1:$bal" --request "$work/pillars.json" \
  --replay "$work/replay.jsonl" --sink stdout >"$work/follow.out" 2>"$work/follow.log" ||
  { tail -3 "$work/follow.log"; echo "compose: FAILED: follow"; exit 1; }
d1=$(($(metric "$m1" "$ok") - b1)) d2=$(($(metric "$m2" "$ok") - b2))
[ $((d1 + d2)) = 10 ] && [ "$d1" -gt 0 ] && [ "$d2" -gt 0 ] ||
  { echo "compose: FAILED: one connection's 10 plans went $d1 / $d2"; exit 1; }
echo "compose: one client connection, 10 plans: $d1 on replica 1, $d2 on replica 2 (balanced per call)"

# ---- Prometheus sees every replica --------------------------------------------------------------
instances=""
for _ in $(seq 1 60); do
  instances=$(/usr/bin/python3 - "$prom" <<'PY'
import json, sys, urllib.request, urllib.parse
q = urllib.parse.quote('count by (instance) ({__name__=~"aquavis_.+", job="aquavis"})')
try:
    r = json.load(urllib.request.urlopen(f"http://127.0.0.1:{sys.argv[1]}/api/v1/query?query={q}", timeout=5))
    print(" ".join(sorted(x["metric"]["instance"] for x in r["data"]["result"])))
except OSError:
    print("")
PY
)
  [ "$(echo "$instances" | wc -w)" = 2 ] && break
  sleep 1
done
[ "$instances" = "aquavis-1:9464 aquavis-2:9464" ] ||
  { echo "compose: FAILED: Prometheus has aquavis_ series for '$instances'"; exit 1; }
echo "compose: Prometheus returns aquavis_ series for $instances"

# ---- a replica killed mid-run: no call lost ------------------------------------------------------
/usr/bin/python3 "$root/deploy/container/slow_request.py" "$work/pillars.json" "$work/slow.json" 0.4
run_calls() {  # run_calls N LOG: N plans of 0.4 s, one at a time; the failures go to LOG
  local n=$1 log=$2 i
  for i in $(seq 1 "$n"); do
    "$tools/client/aquavis" plan --server "127.0.0.1:$bal" --request "$work/slow.json" \
      --deadline 30 --out /dev/null 2>>"$log.summary" || echo "call $i failed" >>"$log"
  done
}
: >"$work/a.fail"; : >"$work/b.fail"
run_calls 15 "$work/a.fail" & a=$!
run_calls 15 "$work/b.fail" & b=$!
sleep 1
victim=$(podman ps -q --filter "label=com.docker.compose.project=$project" \
  --filter "label=com.docker.compose.service=aquavis-2")
for _ in $(seq 1 200); do  # kill it while it is planning
  in_flight=$(metric "$m2" aquavis_in_flight_requests)
  [ "$in_flight" = 1 ] && break
  sleep 0.02
done
[ "$in_flight" = 1 ] || { echo "compose: FAILED: replica 2 never had a call in flight"; exit 1; }
podman kill --signal KILL "$victim" >/dev/null
wait $a; wait $b
failed=$(cat "$work/a.fail" "$work/b.fail" | wc -l)
[ "$failed" = 0 ] || { cat "$work/a.fail.summary" "$work/b.fail.summary" | grep -v "^aquavis: [A-Z_]*, M" | tail -5; echo "compose: FAILED: $failed calls lost"; exit 1; }
answered=$(cat "$work/a.fail.summary" "$work/b.fail.summary" | grep -c "^aquavis: NO_SAFE_TRAJECTORY, M")
[ "$answered" = 30 ] || { echo "compose: FAILED: $answered of 30 calls answered"; exit 1; }
echo "compose: replica 2 killed (SIGKILL) with a call in flight on it, during 30 calls from 2 clients: all 30 answered"
echo "compose: PASSED"
