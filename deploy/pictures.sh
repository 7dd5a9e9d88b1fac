#!/usr/bin/env bash
# The pictures in docs/pictures/, one command: installs and builds what is missing, starts
# aquavis-server on loopback, plans built-in scenes with `aquavis plan --compare --svg --html`,
# renders the SVGs to PNG (rsvg-convert) and screenshots the 3D viewer (headless chromium).
# Usage: deploy/pictures.sh [OUT_DIR]   (OUT_DIR: docs/pictures; scenes: pillars, shipwreck, ledge,
#        seabed_pillars, wall_gap)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/docs/pictures}
"$root/deploy/install-deps.sh" >/dev/null
build="$root/build/release"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DAQUAVIS_BUILD_TESTS=OFF -DAQUAVIS_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target aquavis-server aquavis aquavis-scene
work="$build/pictures"
rm -rf "$work" && mkdir -p "$work" "$out"
. "$root/deploy/server-lib.sh"
start_server "$build/server/aquavis-server" "$work" --workers 1
for scene in pillars shipwreck ledge seabed_pillars wall_gap; do
  "$build/sim/aquavis-scene" "$scene" --out "$work/$scene.json"
  "$build/client/aquavis" plan --server "127.0.0.1:$port" --deadline 120 \
    --request "$work/$scene.json" --out "$work/$scene.plan.json" --compare \
    --svg "$work/$scene" --html "$out/${scene}_viewer.html"
  for pic in top side visibility; do
    rsvg-convert -o "$out/${scene}_$pic.png" "$work/$scene/$pic.svg"
  done
  chromium --headless --no-sandbox --disable-gpu --no-first-run \
    --user-data-dir="$work/profile" --virtual-time-budget=5000 --window-size=1400,800 \
    --screenshot="$out/${scene}_viewer.png" "file://$out/${scene}_viewer.html" 2>/dev/null
done
echo "pictures: $(ls "$out" | wc -l) files in $out"
