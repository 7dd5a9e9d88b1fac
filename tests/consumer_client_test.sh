#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, starts the *installed* aquavis-server on loopback,
# then configures, builds and runs tests/consumer_client against the installed client package
# with find_package(AquaVis CONFIG REQUIRED COMPONENTS client).
set -euo pipefail
build=$1 src=$2 work=$3 sanitize=${4:-}
"$(dirname "$0")/consumer_build.sh" "$build" "$src/tests/consumer_client" "$work" "$sanitize"
"$work/prefix/bin/aquavis-server" --listen 127.0.0.1:0 --metrics-address off --workers 1 \
  --port-file "$work/ports" 2>"$work/server.log" &
server=$!
trap 'kill -TERM $server 2>/dev/null || true; wait $server || true' EXIT
for _ in $(seq 600); do grep -q serving: "$work/server.log" 2>/dev/null && break; sleep 0.1; done
port=$(awk '/grpc_port/ {print $2}' "$work/ports")
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/build/client_consumer" "127.0.0.1:$port"
