#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs tests/consumer
# against it with find_package(AquaVis CONFIG REQUIRED COMPONENTS planner).
set -euo pipefail
build=$1 src=$2 work=$3 sanitize=${4:-}
"$(dirname "$0")/consumer_build.sh" "$build" "$src/tests/consumer" "$work" "$sanitize"
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/build/consumer"
