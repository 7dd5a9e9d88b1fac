#!/usr/bin/env bash
# Quick start 2: install dependencies, build everything with warnings and ASan/UBSan, run the whole
# test suite with ctest (including the find_package consumer project against an installed tree)
# and the lint (clang-format and clang-tidy, deploy/lint.sh) beside it.
# Usage: deploy/run-tests.sh            AQUAVIS_SANITIZE= deploy/run-tests.sh  (no sanitizers)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/deploy/install-deps.sh"
sanitize=${AQUAVIS_SANITIZE-address,undefined}
# ccache (CMakeLists.txt uses it where installed): paths relative to the checkout and no working
# directory in the hash, so that a fresh clone elsewhere on this machine hits the cache.
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
# The test binaries use precompiled headers, which ccache caches only with these sloppiness flags.
export CCACHE_SLOPPINESS=${CCACHE_SLOPPINESS:-pch_defines,time_macros}
build="$root/build/test${sanitize:+-sanitized}"
# Benchmarks are programs, not tests (docs/benchmarks.md); leaving them out keeps CI within its
# 20 minutes on 2 cores. AQUAVIS_BUILD_BENCH=ON deploy/run-tests.sh builds them too.
# Line tables only (-g1): sanitizer reports keep file:line, and the build is minutes shorter.
# The test code itself at -Og (AQUAVIS_TEST_CXX_FLAGS): half its compile time, the code under test
# stays at -O2.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DAQUAVIS_TEST_CXX_FLAGS="${AQUAVIS_TEST_CXX_FLAGS--Og}" \
  -DAQUAVIS_SANITIZE="$sanitize" -DAQUAVIS_BUILD_BENCH="${AQUAVIS_BUILD_BENCH:-OFF}" >/dev/null
cmake --build "$build" -j "$(nproc)"
# clang-tidy beside the tests, at the lowest priority: it takes the cores the tests leave idle
# (their servers wait, their sockets sleep) and gives them back at once when a test needs them,
# so a test's timing is as without it. Its findings are cached (deploy/tidy_cached.py): on a
# machine that has checked the tree before it takes seconds. AQUAVIS_LINT=0: no lint.
lint_log="$build/lint.log"
lint_pid=
if [ "${AQUAVIS_LINT:-1}" != 0 ]; then
  nice -n 19 "$root/deploy/lint.sh" "$build" >"$lint_log" 2>&1 &
  lint_pid=$!
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" || status=$?
if [ -n "$lint_pid" ]; then
  if wait "$lint_pid"; then
    tail -n 2 "$lint_log"
  else
    echo "run-tests: the lint failed (deploy/lint.sh $build):" >&2
    cat "$lint_log" >&2
    status=1
  fi
fi
exit "$status"
