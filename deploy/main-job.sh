#!/usr/bin/env bash
# The main job on built binaries: starts aquavis-server on loopback, plans the built-in Pillars
# scene through the aquavis CLI in AquaVis and AquaNav mode, prints the side-by-side table (M,
# length, minimum clearance, planning time), writes the pictures, stops the server.
# Usage: deploy/main-job.sh BUILD_DIR OUT_DIR [SCENE]
set -euo pipefail
build=$1 out=$2 scene=${3:-pillars}
mkdir -p "$out"
"$build/sim/aquavis-scene" "$scene" --out "$out/$scene.request.json"
. "$(dirname "$0")/server-lib.sh"
start_server "$build/server/aquavis-server" "$out"
for mode in aquavis aquanav; do
  flag=""
  if [ "$mode" = aquanav ]; then flag=--aquanav; fi
  "$build/client/aquavis" plan --server "127.0.0.1:$port" --request "$out/$scene.request.json" \
    $flag --out "$out/$mode.json" --csv "$out/$mode.waypoints.csv" --svg "$out/$mode" \
    2>"$out/$mode.summary"
done
echo
version=$(sed -nE 's/.*\(aquavis-server ([^)]*)\)$/\1/p' "$out/aquavis.summary")
echo "Scene $scene, planned through aquavis-server $version (127.0.0.1:$port) with the aquavis CLI:"
echo
printf '%-8s  %-22s  %6s  %9s  %18s  %12s\n' mode outcome M "length m" "min clearance m" "planning ms"
for mode in aquavis aquanav; do
  # "aquavis: CONVERGED, M 0.900, length 12.84 m, min clearance 0.735 m, 71.9 ms (aquavis-server V)"
  sed -E 's/^aquavis: ([A-Z_]+), M ([0-9.]+), length ([0-9.]+) m, min clearance ([0-9.]+) m, ([0-9.]+) ms.*$/\1 \2 \3 \4 \5/' \
    "$out/$mode.summary" | while read -r outcome m len clr ms; do
      printf '%-8s  %-22s  %6s  %9s  %18s  %12s\n' "$mode" "$outcome" "$m" "$len" "$clr" "$ms"
    done
done
echo
echo "Pictures (top view, side view, visible objectives per state): $out/aquavis/*.svg, $out/aquanav/*.svg"
echo "Responses: $out/aquavis.json, $out/aquanav.json; follower waypoints: $out/*.waypoints.csv"
