#!/usr/bin/env bash
# Installs the build tree into a scratch prefix, then configures, builds and runs tests/consumer
# against it with find_package(AquaVis CONFIG REQUIRED COMPONENTS planner).
set -euo pipefail
build=$1 src=$2 work=$3 sanitize=${4:-}
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
flags=""
if [ -n "$sanitize" ]; then flags="-fsanitize=$sanitize"; fi
cmake -S "$src/tests/consumer" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$work/build" >/dev/null
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/build/consumer"
