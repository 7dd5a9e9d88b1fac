#!/usr/bin/env bash
# Makes the base image where no image registry is reachable: Debian 12 from Debian's own packages
# (`debootstrap --variant=minbase bookworm`), imported into podman as
# localhost/debian-minbase:bookworm. Cached: the root tree under $AQUAVIS_CACHE (default
# /var/cache/aquavis) and the image itself; a second run does nothing.
# Usage: deploy/container/base.sh            (as root)
set -euo pipefail
image=localhost/debian-minbase:bookworm
cache=${AQUAVIS_CACHE:-/var/cache/aquavis}
mkdir -p "$cache"
# One maker at a time (tests run in parallel); the others wait, then find the image.
exec 9>"$cache/.lock"
flock 9
if podman image exists "$image"; then
  echo "base: $image exists"
  exit 0
fi
if [ ! -f "$cache/rootfs/etc/debian_version" ]; then
  echo "base: debootstrap --variant=minbase bookworm (a minute or two)"
  rm -rf "$cache/rootfs.tmp"
  debootstrap --variant=minbase bookworm "$cache/rootfs.tmp" http://deb.debian.org/debian >/dev/null
  mv "$cache/rootfs.tmp" "$cache/rootfs"
fi
# Slim, as Debian's own -slim images are: no documentation, man pages or translations, now or from
# packages installed later; no package lists or downloaded .debs kept.
mkdir -p "$cache/rootfs/etc/dpkg/dpkg.cfg.d" "$cache/rootfs/etc/apt/apt.conf.d"
cat >"$cache/rootfs/etc/dpkg/dpkg.cfg.d/01-aquavis-slim" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
CFG
echo 'APT::Keep-Downloaded-Packages "false";' >"$cache/rootfs/etc/apt/apt.conf.d/01-aquavis-slim"
tar -C "$cache/rootfs" -c --exclude='./var/cache/apt/archives/*.deb' \
  --exclude='./var/lib/apt/lists/*_*' --exclude='./usr/share/locale/*' \
  --exclude='./usr/share/man/*/*' --exclude='./usr/share/doc/*/[!c]*' . |
  podman import --quiet - "$image" >/dev/null
echo "base: imported $image"
