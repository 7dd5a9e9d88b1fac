#!/usr/bin/env bash
# Worst memory amplification of one request: a server with one solver worker per case, the
# worker's peak resident memory (VmHWM) before and after the call, divided by the request's bytes
# on the wire (from the server's request log). Cases: the hostile requests at the default limits
# (made by amplification_cases.py) and built-in scenes (aquavis-scene) for comparison.
# Usage: bench/hardening/amplification.sh BUILD_DIR OUT_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:?usage: amplification.sh BUILD_DIR OUT_DIR}
out=${2:?usage: amplification.sh BUILD_DIR OUT_DIR}
mkdir -p "$out/cases"
/usr/bin/python3 "$root/bench/hardening/amplification_cases.py" "$out/cases"
for s in pillars shipwreck dense_clutter:3 seabed_hull; do
  "$build/sim/aquavis-scene" "$s" --out "$out/cases/scene-${s//:/-}.json" >/dev/null
done
printf '%-28s %12s %12s %10s %s\n' case request_bytes peak_growth bytes/byte code
for c in "$out"/cases/*.json; do
  dir=$(mktemp -d)
  "$build/server/aquavis-server" --listen 127.0.0.1:0 --metrics-address off --workers 1 \
    --port-file "$dir/ports" --log-level info 2>"$dir/log" &
  srv=$!
  for _ in $(seq 200); do [[ -s $dir/ports ]] && break; sleep 0.05; done
  port=$(awk '/grpc_port/ {print $2}' "$dir/ports")
  for _ in $(seq 600); do
    [[ $("$build/client/aquavis" health --server "127.0.0.1:$port" 2>/dev/null) == SERVING ]] && break
    sleep 0.1
  done
  worker=$(pgrep -P "$srv" | head -1)
  before=$(awk '/VmHWM/ {print $2}' "/proc/$worker/status")
  "$build/client/aquavis" plan --server "127.0.0.1:$port" --request "$c" --deadline 120 \
    --out "$dir/resp.json" >/dev/null 2>&1 || true
  after=$(awk '/VmHWM/ {print $2}' "/proc/$worker/status" 2>/dev/null || echo "$before")
  line=$(grep '"msg":"request"' "$dir/log" | tail -1)
  bytes=$(sed -n 's/.*"bytes":\([0-9]*\).*/\1/p' <<<"$line")
  code=$(sed -n 's/.*"code":"\([A-Z_]*\)".*/\1/p' <<<"$line")
  growth=$(( (after - before) * 1024 ))
  ratio=$(awk -v g="$growth" -v b="${bytes:-1}" 'BEGIN {printf "%.1f", g / b}')
  printf '%-28s %12s %12s %10s %s\n' "$(basename "$c" .json)" "$bytes" "$growth" "$ratio" "$code"
  kill -TERM "$srv"; wait "$srv" 2>/dev/null || true
  rm -rf "$dir"
done
