#!/usr/bin/env bash
# Peak memory per input byte over the committed fuzz corpora (docs/hardening.md, "Amplification"):
# every input of a target replayed alone in a fresh process (the Release build's <target>_replay),
# its peak resident set against the same program on an empty input.
# Usage: bench/hardening/corpus_amplification.sh BUILD_DIR [TARGET...]
#        e.g. bench/hardening/corpus_amplification.sh build/rel
# Prints, per target: inputs, the baseline, the largest growth and the largest growth per byte
# among inputs of at least 1 kB (below that a few pages of fixed working set dominate any ratio),
# each with its input.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: corpus_amplification.sh BUILD_DIR [TARGET...]}
shift
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(request_fuzz collision_world_fuzz dbscan_fuzz framing_fuzz)
empty=$(mktemp)
trap 'rm -f "$empty"' EXIT
peak_kb() { /usr/bin/time -f %M "$1" "$2" 2>&1 >/dev/null | tail -1; }
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/${t}_replay
  [[ -x $bin ]] || { echo "corpus_amplification: no $bin" >&2; exit 2; }
  base=$(peak_kb "$bin" "$empty")
  n=0 max_growth=0 max_growth_file=- max_ratio=0 max_ratio_file=- max_ratio_growth=0
  for f in "$root/tests/fuzz/corpus/$t"/*; do
    size=$(stat -c %s "$f")
    [[ $size -gt 0 ]] || continue
    kb=$(peak_kb "$bin" "$f")
    growth=$(((kb - base) * 1024))
    ((growth > 0)) || growth=0
    n=$((n + 1))
    if ((growth > max_growth)); then max_growth=$growth max_growth_file=$(basename "$f"); fi
    # Integer ratio x1000 to stay in bash arithmetic.
    ratio=$((growth * 1000 / size))
    if ((size >= 1024 && ratio > max_ratio)); then
      max_ratio=$ratio max_ratio_file=$(basename "$f") max_ratio_growth=$growth
    fi
  done
  printf '%s: %d inputs, baseline %d kB; largest growth %d B (%s); largest per byte (>= 1 kB inputs) %d.%03d B/B (%s, %d B)\n' \
    "$t" "$n" "$base" "$max_growth" "$max_growth_file" $((max_ratio / 1000)) $((max_ratio % 1000)) \
    "$max_ratio_file" "$max_ratio_growth"
done
