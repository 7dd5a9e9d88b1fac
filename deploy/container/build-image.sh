#!/usr/bin/env bash
# Builds the aquavis-server image with podman on the debootstrap base (base.sh):
#   build-image.sh --prebuilt BUILD_DIR TAG   the `prebuilt` target around BUILD_DIR's binaries
#                                             (no compiling; sanitizer runtimes added if needed)
#   build-image.sh --full TAG                 the full multi-stage build (compiles in the image)
# Prints "build-image: TAG (target T) in S s, N MB". Build output: $TMPDIR/aquavis-build-image.log.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
mode=$1
if [ "$mode" = --prebuilt ]; then build=$(cd "$2" && pwd); tag=$3; else tag=$2; fi
"$root/deploy/container/base.sh" >/dev/null
export CONTAINERS_CONF=${CONTAINERS_CONF:-$root/deploy/container/containers.conf}
log=${TMPDIR:-/tmp}/aquavis-build-image.log
args=(--build-arg BASE=localhost/debian-minbase:bookworm --network host --format docker)
if [ "$mode" = --prebuilt ]; then
  work=$(mktemp -d /tmp/aquavis-image.XXXXXX)
  trap 'rm -rf "$work"' EXIT
  cmake --install "$build" --prefix "$work/install" >/dev/null
  mkdir -p "$work/context/prebuilt/bin" "$work/context/prebuilt/lib"
  cp "$work/install/bin/aquavis-server" "$work/install/bin/aquavis-probe" "$work/context/prebuilt/bin/"
  cp -a "$work/install/lib/"libaquavis_*.so* "$work/context/prebuilt/lib/"
  # The Debian packages of every shared library the host's binaries load (a sanitized or
  # differently configured build may need more than the runtime stage has); those the stage has
  # already are no-ops.
  # One dpkg -S for all of them (each path as loaded, and with /usr added or taken away for the
  # merged-/usr aliases): a call per library took half a minute on a machine with many packages.
  paths=()
  while read -r lib; do
    real=$(readlink -f "$lib")
    paths+=("$real" "/usr$real" "${real#/usr}")
  done < <(for exe in "$work/context/prebuilt/bin/"*; do
    LD_LIBRARY_PATH="$work/context/prebuilt/lib" ldd "$exe" | awk '/=> \// {print $3}'
  done | grep -v libaquavis_ | sort -u)
  { dpkg -S "${paths[@]}" 2>/dev/null || true; } | cut -d: -f1 | sort -u \
    >"$work/context/prebuilt/extra-packages"
  target=prebuilt context=$work/context
else
  target=runtime context=$root
fi
t0=$(($(date +%s%N) / 1000000))
podman build "${args[@]}" --target "$target" -f "$root/deploy/container/Dockerfile" -t "$tag" \
  "$context" >"$log" 2>&1 || { tail -20 "$log"; echo "build-image: FAILED (log: $log)"; exit 1; }
ms=$(($(date +%s%N) / 1000000 - t0))
size=$(podman image inspect --format '{{.Size}}' "$tag")
printf 'build-image: %s (target %s) in %d.%03d s, %d MB\n' "$tag" "$target" $((ms / 1000)) \
  $((ms % 1000)) $((size / 1000000))
