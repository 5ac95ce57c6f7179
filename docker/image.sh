#!/usr/bin/env bash
# make image: docker/Dockerfile built FROM a Debian 12 base (README "The image").
#   docker/image.sh IMAGE BASE MIRROR WORKDIR
# A local BASE (localhost/...) is made first by docker/base.sh from Debian's
# packages at MIRROR (once: kept while its tag exists); any other BASE
# (debian:bookworm-slim) is the engine's to pull.  The engine and its flags
# are docker/engine.sh's.  podman builds with --format docker: its default
# OCI format has no HEALTHCHECK, and drops the Dockerfile's.
set -euo pipefail
cd "$(dirname "$0")/.."
image=$1 base=$2 mirror=$3 work=$4
ENGINE=$(bash docker/engine.sh | sed -n 's/^ENGINE=//p')
[ -n "$ENGINE" ] || exit 1
case $base in
localhost/*) bash docker/base.sh "$ENGINE" "$base" "$mirror" "$work" ;;
esac
eval "$(IMAGE_ENGINE=$ENGINE bash docker/engine.sh "$base")"
fmt=""
[ "$ENGINE" = podman ] && fmt="--format docker"
# shellcheck disable=SC2086
set -- $ENGINE $ENGINE_FLAGS build $fmt --build-arg "BASE=$base" -t "$image" -f docker/Dockerfile .
echo "$*"
start=$(date +%s)
"$@"
echo "image $image built in $(($(date +%s) - start)) s;" \
  "$("$ENGINE" image inspect --format '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}')"
