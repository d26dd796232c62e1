#!/usr/bin/env bash
# Builds the debian:bookworm-slim base image locally when the Docker engine does not have it:
# on machines whose engine reaches no image registry, deploy/Dockerfile then works unchanged
# (with a registry, `docker pull debian:bookworm-slim` does the same). debootstrap's minbase
# variant from Debian's archive, apt caches and docs removed, imported with `docker import`.
#
#   deploy/make-base-image.sh [IMAGE]      default debian:bookworm-slim; MIRROR=... to choose
set -euo pipefail

image=${1:-debian:bookworm-slim}
mirror=${MIRROR:-http://deb.debian.org/debian}

if docker image inspect "$image" >/dev/null 2>&1; then
  echo "make-base-image: $image is present"
  exit 0
fi
as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }
if ! command -v debootstrap >/dev/null 2>&1; then
  as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends debootstrap
fi
rootfs=$(mktemp -d /tmp/cfsnav-rootfs.XXXXXX)
trap 'as_root rm -rf "$rootfs"' EXIT
echo "make-base-image: debootstrap bookworm from $mirror (a few minutes)"
as_root debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null
as_root rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin "$rootfs"/usr/share/doc/* \
  "$rootfs"/usr/share/man/* "$rootfs"/usr/share/locale/*
as_root tar -C "$rootfs" -c . | docker import --change 'CMD ["bash"]' - "$image" >/dev/null
echo "make-base-image: built $image ($(docker image inspect -f '{{.Size}}' "$image") bytes)"
