#!/usr/bin/env bash
# The paper's experiments, one command: installs and builds what is missing, starts
# aquavis-server on loopback, runs aquavis-experiments against it (closed-loop Pillars and
# Shipwreck, AquaNav versus AquaVis; the sensitivity analysis against Table I), writes
# docs/experiments.md and its pictures under docs/experiments/, stops the server.
# Usage: deploy/experiments.sh [OUT_DIR] [aquavis-experiments flags...]   (OUT_DIR: docs)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs}
shift || true
"$root/deploy/install-deps.sh"
build="$root/build/release"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DAQUAVIS_BUILD_TESTS=OFF -DAQUAVIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target aquavis-server aquavis-experiments
work="$build/experiments-server"
mkdir -p "$work"
. "$root/deploy/server-lib.sh"
start_server "$build/server/aquavis-server" "$work"
"$build/sim/aquavis-experiments" --server "127.0.0.1:$port" --out "$out" "$@"
