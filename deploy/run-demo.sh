#!/usr/bin/env bash
# Quick start 1: install dependencies, build, and run the main job on the built-in Pillars scene.
# Usage: deploy/run-demo.sh [aquavis-demo flags, e.g. --robot aqua2_dual]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
cmake -S "$root" -B "$root/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DAQUAVIS_BUILD_TESTS=OFF -DAQUAVIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$root/build/release" --target aquavis-demo
"$root/build/release/sim/aquavis-demo" "$@"
