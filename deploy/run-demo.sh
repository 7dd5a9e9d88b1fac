#!/usr/bin/env bash
# Quick start 1: install dependencies, build, and run the main job on the built-in Pillars scene:
# aquavis-server on loopback, AquaVis and AquaNav plans through the aquavis CLI, the side-by-side
# table and the pictures (deploy/main-job.sh).
# Usage: deploy/run-demo.sh [SCENE]   (pillars by default; open_water, shipwreck, clutter:N, ...)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
cmake -S "$root" -B "$root/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DAQUAVIS_BUILD_TESTS=OFF -DAQUAVIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$root/build/release" --target aquavis-server aquavis aquavis-scene aquavis-demo
"$root/deploy/main-job.sh" "$root/build/release" "$root/build/demo" "${1:-pillars}"
