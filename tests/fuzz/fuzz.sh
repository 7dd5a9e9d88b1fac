#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan + coverage of every library) and fuzzes
# one of them, starting from its committed corpus (docs/hardening.md).
# Usage: tests/fuzz/fuzz.sh TARGET SECONDS      e.g. tests/fuzz/fuzz.sh request_fuzz 3600
#        tests/fuzz/fuzz.sh --build             (build only)
#        FUZZ_KEEP_GOING=1 FUZZ_NO_BUILD=1 tests/fuzz/fuzz.sh TARGET 3600   (the recorded runs)
# Inputs found to add coverage go to build/fuzz/work/TARGET; crashes, leaks and timeouts to
# build/fuzz/artifacts/TARGET/ (add each, once fixed, to tests/fuzz/corpus/TARGET/ as regress-*).
set -euo pipefail
root=${AQUAVIS_ROOT:-$(cd "$(dirname "$0")/../.." && pwd)}
build=${AQUAVIS_FUZZ_BUILD:-$root/build/fuzz}
targets="request_fuzz collision_world_fuzz dbscan_fuzz framing_fuzz"
if [[ ! -f $build/build.ninja ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DAQUAVIS_FUZZ=ON \
    -DAQUAVIS_SANITIZE=address,undefined -DAQUAVIS_BUILD_BENCH=OFF >/dev/null
fi
# FUZZ_NO_BUILD=1: use the binaries as built (several runs at once must not rebuild together).
if [[ ${FUZZ_NO_BUILD:-0} != 1 ]]; then
  # shellcheck disable=SC2086
  cmake --build "$build" -j "$(nproc)" --target $(for t in $targets; do echo "${t}_fuzz"; done)
fi
[[ ${1:-} == --build ]] && exit 0
target=${1:?usage: fuzz.sh TARGET SECONDS}
seconds=${2:?usage: fuzz.sh TARGET SECONDS}
[[ " $targets " == *" $target "* ]] || { echo "fuzz.sh: unknown target '$target' ($targets)" >&2; exit 2; }
work=$build/work/$target
artifacts=$build/artifacts/$target
mkdir -p "$work" "$artifacts"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# -rss_limit_mb and -timeout: an input over 2 GiB or 10 s is a finding (a bounded-cost failure).
# FUZZ_KEEP_GOING=1 (the long runs): fork mode, going on past crashes, every one saved.
keep_going=()
[[ ${FUZZ_KEEP_GOING:-0} == 1 ]] && keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
"$build/tests/fuzz/${target}_fuzz" "$work" "$root/tests/fuzz/corpus/$target" "${keep_going[@]}" \
  -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
  -artifact_prefix="$artifacts/" -print_final_stats=1 -close_fd_mask=1 2>&1 |
  tee "$build/$target.log" | grep -E "^#[0-9]+ +(INITED|DONE|pulse)|stat::|==ERROR|SUMMARY|Done" || true
echo "fuzz.sh: $target: $(ls "$artifacts" | wc -l) artifacts in $artifacts; log $build/$target.log"
