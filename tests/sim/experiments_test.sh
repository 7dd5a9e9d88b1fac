#!/usr/bin/env bash
# The one-command experiments on built binaries: aquavis-server on loopback, aquavis-experiments
# against it; checks what it writes (the report's tables, the sign verdict, parseable pictures).
# Usage: experiments_test.sh SERVER_BINARY EXPERIMENTS_BINARY WORK_DIR
set -euo pipefail
server_bin=$1 experiments_bin=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
. "$(dirname "$0")/../../deploy/server-lib.sh"
start_server "$server_bin" "$work"
fail() { echo "experiments test: $*" >&2; exit 1; }
# Bad flags are named and exit 2.
set +e
"$experiments_bin" --server "127.0.0.1:$port" --out "$work/out" --part nope 2>"$work/err"
[ $? -eq 2 ] && grep -q -- "--part" "$work/err" || fail "a bad --part is not refused by name"
set -e
# Two sensitivity plans in flight (the server has a worker per core): the --jobs path end to end.
"$experiments_bin" --server "127.0.0.1:$port" --jobs 2 --out "$work/out" >"$work/stdout" 2>"$work/progress"
grep -q "v_w signs: paper's" "$work/stdout" || fail "v_w signs differ: $(cat "$work/stdout")"
grep -q "50/50 sensitivity plans" "$work/progress" || fail "no progress bar"
md="$work/out/experiments.md"
for world in pillars shipwreck; do
  for mode in AquaNav AquaVis; do
    # Every closed-loop run reaches its goal.
    grep -q "^| $world | $mode | yes |" "$md" || fail "$world $mode did not reach its goal"
  done
  for pic in top features; do
    /usr/bin/python3 -c "import sys, xml.dom.minidom as m; d = m.parse(sys.argv[1]); \
      assert d.getElementsByTagName('polyline'), 'no lines'" "$work/out/experiments/${world}_$pic.svg" ||
      fail "${world}_$pic.svg does not parse"
  done
done
grep -q "^| Traj. Len. | paper |" "$md" || fail "no Table I beside ours"
# The v_w signs are determined: each of the three fits' v_w coefficient is two standard errors away
# from zero (the "ours" rows: "| | ours | q ± se | ... |", v_w the sixth weight).
/usr/bin/python3 - "$md" <<'PY' || fail "a v_w coefficient is within two standard errors of 0"
import sys
rows = [l for l in open(sys.argv[1], encoding="utf-8") if l.startswith("| | ours |")]
assert len(rows) == 3, rows
for row in rows:
    q, se = (float(x) for x in row.split("|")[8].split("±"))
    assert abs(q) > 2 * se, row
PY
[ "$(wc -l <"$work/out/experiments/sensitivity_runs.csv")" -eq 51 ] || fail "not 50 runs in the CSV"
echo "experiments test: ok"
