#!/usr/bin/env bash
# Installs the build tree into WORK/prefix and configures and builds the downstream PROJECT there
# against it (find_package(AquaVis CONFIG ...)), with the same sanitizers as the tree.
# Usage: consumer_build.sh BUILD PROJECT WORK [SANITIZE]
set -euo pipefail
build=$1 project=$2 work=$3 sanitize=${4:-}
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
flags=""
if [ -n "$sanitize" ]; then flags="-fsanitize=$sanitize"; fi
cmake -S "$project" -B "$work/build" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$work/build" >/dev/null
