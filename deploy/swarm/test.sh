#!/usr/bin/env bash
# deploy/swarm-stack.yaml on Docker's swarm mode, on this machine:
#   * 2 replicas healthy behind HAProxy; plans go through;
#   * a task killed with `docker kill` is replaced by the swarm, and no call of a retrying client
#     is lost meanwhile;
#   * a rolling update (`docker service update --force`) completes under load with no failed call.
# Starts dockerd (--iptables=false --bridge=none) and a one-node swarm if none runs; the images
# are built with podman (deploy/container/build-image.sh, the compose file's balancer and
# Prometheus) and loaded into Docker. Prints "swarm: PASSED" or fails; "swarm: SKIPPED: <reason>"
# only where dockerd cannot start.
# Usage: deploy/swarm/test.sh --prebuilt BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
[ "${1:-}" = --prebuilt ] || { echo "usage: $0 --prebuilt BUILD_DIR" >&2; exit 2; }
build=$(cd "$2" && pwd)
export CONTAINERS_CONF=$root/deploy/container/containers.conf
work=$(mktemp -d /tmp/aquavis-swarm.XXXXXX)
stack=aquavis-test

if ! docker info >/dev/null 2>&1; then
  if ! command -v dockerd >/dev/null && [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends docker.io >/dev/null
  fi
  command -v dockerd >/dev/null || { echo "swarm: SKIPPED: no dockerd (Debian's docker.io)"; exit 0; }
  dockerd --iptables=false --bridge=none >"$work/dockerd.log" 2>&1 &
  for _ in $(seq 1 60); do docker info >/dev/null 2>&1 && break; sleep 0.5; done
  docker info >/dev/null 2>&1 || { echo "swarm: SKIPPED: dockerd does not start: $(tail -1 "$work/dockerd.log")"; exit 0; }
fi
if [ "$(docker info --format '{{.Swarm.LocalNodeState}}')" != active ]; then
  docker swarm init --advertise-addr 127.0.0.1 >/dev/null
fi
cleanup() {
  docker stack rm "$stack" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

# ---- images --------------------------------------------------------------------------------------
"$root/deploy/container/build-image.sh" --prebuilt "$build" localhost/aquavis-server:swarm-test |
  sed 's/^/swarm: /'
base=localhost/debian-minbase:bookworm
podman build -q --network host --build-arg BASE=$base -f "$root/deploy/compose/haproxy.Dockerfile" \
  -t localhost/aquavis-balancer:latest "$root/deploy/compose" >/dev/null
podman build -q --network host --build-arg BASE=$base -f "$root/deploy/compose/prometheus.Dockerfile" \
  -t localhost/aquavis-prometheus:latest "$root/deploy" >/dev/null
for image in localhost/aquavis-server:swarm-test localhost/aquavis-balancer:latest \
             localhost/aquavis-prometheus:latest; do
  podman save "$image" | docker load >/dev/null
done

# ---- ports: a prefix whose slots 1 and 2 are free ------------------------------------------------
free() { ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
grpc_prefix="" metrics_prefix=""
for p in 5106 5206 5306 5406 5506; do free "${p}1" && free "${p}2" && { grpc_prefix=$p; break; }; done
for p in 957 967 977 987 997; do free "${p}1" && free "${p}2" && { metrics_prefix=$p; break; }; done
balancer=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
prometheus=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
export AQUAVIS_IMAGE=localhost/aquavis-server:swarm-test AQUAVIS_GRPC_PREFIX=$grpc_prefix
export AQUAVIS_METRICS_PREFIX=$metrics_prefix AQUAVIS_BALANCER_PORT=$balancer
export AQUAVIS_PROMETHEUS_PORT=$prometheus
docker stack deploy -c "$root/deploy/swarm-stack.yaml" "$stack" >/dev/null

probe() { "$build/client/aquavis-probe" --quiet --server "127.0.0.1:$1" --timeout 1; }
healthy() {  # both replicas healthy and the balancer serving
  [ "$(docker ps --filter "label=com.docker.swarm.service.name=${stack}_aquavis" \
        --filter health=healthy -q | wc -l)" = 2 ] && probe "${grpc_prefix}1" &&
    probe "${grpc_prefix}2" && probe "$balancer"
}
for _ in $(seq 1 120); do healthy && break; sleep 1; done
healthy || { docker service ps "${stack}_aquavis" --no-trunc | head; echo "swarm: FAILED: not healthy"; exit 1; }
echo "swarm: 2 replicas healthy on 127.0.0.1:${grpc_prefix}1, ${grpc_prefix}2; HAProxy on $balancer"

"$build/sim/aquavis-scene" pillars --out "$work/pillars.json"
/usr/bin/python3 "$root/deploy/container/slow_request.py" "$work/pillars.json" "$work/slow.json" 0.3
# Load: two clients planning one call after another (0.3 s each) until told to stop.
client() {
  local log=$1 n=0
  while [ ! -f "$work/stop" ]; do
    n=$((n + 1))
    "$build/client/aquavis" plan --server "127.0.0.1:$balancer" --request "$work/slow.json" \
      --deadline 30 --out /dev/null 2>>"$log.summary" || echo "call $n failed" >>"$log"
  done
  echo "$n" >"$log.count"
}
: >"$work/a"; : >"$work/b"
client "$work/a" & ca=$!
client "$work/b" & cb=$!
sleep 2

# ---- a task killed: replaced ---------------------------------------------------------------------
victim=$(docker ps --filter "label=com.docker.swarm.service.name=${stack}_aquavis" \
  --filter "label=com.docker.swarm.task.name=${stack}_aquavis.2" -q | head -1)
[ -n "$victim" ] || victim=$(docker ps --filter "label=com.docker.swarm.service.name=${stack}_aquavis" -q | head -1)
docker kill "$victim" >/dev/null
for _ in $(seq 1 120); do
  running=$(docker ps --filter "label=com.docker.swarm.service.name=${stack}_aquavis" --filter health=healthy -q)
  [ "$(echo "$running" | wc -w)" = 2 ] && ! grep -q "^${victim:0:12}" <<<"$running" && break
  sleep 1
done
[ "$(echo "$running" | wc -w)" = 2 ] || { echo "swarm: FAILED: the killed task was not replaced"; exit 1; }
echo "swarm: task ${victim:0:12} killed; the swarm replaced it ($(docker service ps "${stack}_aquavis" -q | wc -l) tasks in its history)"

# ---- a rolling update under load -----------------------------------------------------------------
docker service update --force --detach "${stack}_aquavis" >/dev/null
state=""
for _ in $(seq 1 180); do
  state=$(docker service inspect "${stack}_aquavis" --format '{{if .UpdateStatus}}{{.UpdateStatus.State}}{{end}}')
  [ "$state" = completed ] && break
  [ "$state" = rollback_completed ] || [ "$state" = paused ] && break
  sleep 1
done
[ "$state" = completed ] || { echo "swarm: FAILED: the rolling update ended '$state'"; exit 1; }
for _ in $(seq 1 60); do healthy && break; sleep 1; done
sleep 2
touch "$work/stop"
wait $ca; wait $cb
calls=$(($(cat "$work/a.count") + $(cat "$work/b.count")))
failed=$(cat "$work/a" "$work/b" | wc -l)
if [ "$failed" != 0 ]; then
  grep -hv "^aquavis: [A-Z_]*, M" "$work/a.summary" "$work/b.summary" | sort | uniq -c | head -5
  echo "swarm: FAILED: $failed of $calls calls failed"; exit 1
fi
echo "swarm: rolling update completed under load; $calls calls from 2 clients through the kill and the update, none failed"
echo "swarm: PASSED"
