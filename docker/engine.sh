#!/usr/bin/env bash
# How to run containers on this machine, printed as shell assignments:
#   docker/engine.sh [IMAGE]
#   ENGINE=podman|docker   the engine: IMAGE_ENGINE when set, else podman when
#                          `podman info` works, else docker when its daemon answers
#   ENGINE_FLAGS=...       global flags of every podman command (--runtime runc)
#   RUN_FLAGS=...          flags of `podman run` (--ulimit ...)
# With IMAGE, podman's way to run a container is probed on it (a container
# running `true`): as it comes, then with the open-file and process limits
# set to what this machine lets a process raise them to, then the same with
# runc.  Podman's default runtime crun refuses hosts with cgroup v1 beside a
# cgroup v2 with controllers ("hybrid mode"), and podman asks for limits (a
# million open files) that a host without CAP_SYS_RESOURCE refuses; runc and
# explicit limits run there.  Exits 1 with the reason on stderr when no
# engine works (callers skip or fail with it).
set -uo pipefail
image=${1:-}
engine=${IMAGE_ENGINE:-}
if [ -n "$engine" ]; then
  if ! command -v "$engine" >/dev/null || ! timeout 60 "$engine" info >/dev/null 2>&1; then
    echo "no container engine: IMAGE_ENGINE=$engine, and '$engine info' does not work" >&2
    exit 1
  fi
else
  if command -v podman >/dev/null && timeout 60 podman info >/dev/null 2>&1; then
    engine=podman
  elif command -v docker >/dev/null && timeout 30 docker info >/dev/null 2>&1; then
    engine=docker
  else
    echo "no container engine: neither 'podman info' nor 'docker info' works" \
      "(podman: $(command -v podman || echo not installed); docker: $(command -v docker || echo not installed)," \
      "no daemon answers)" >&2
    exit 1
  fi
fi
flags="" run=""
if [ -n "$image" ] && [ "$engine" = podman ]; then
  n=$(ulimit -Hn)
  [ "$n" = unlimited ] && n=1048576
  limits="--ulimit nofile=$n:$n --ulimit nproc=4096:4096"
  found="" why=""
  for rt in "" runc; do
    if [ -n "$rt" ] && ! command -v "$rt" >/dev/null; then
      why="$why; no $rt to try (apt-get install $rt)"
      continue
    fi
    for ul in "" "$limits"; do
      # shellcheck disable=SC2086
      if out=$(timeout 120 podman ${rt:+--runtime $rt} run --rm $ul --entrypoint true "$image" 2>&1); then
        found=1
        flags=${rt:+--runtime $rt} run=$ul
        break 2
      fi
      why="$why; podman ${rt:+--runtime $rt }run $ul: $(echo "$out" | tail -n 1)"
    done
  done
  if [ -z "$found" ]; then
    echo "podman cannot run a container here$why" >&2
    exit 1
  fi
fi
printf 'ENGINE=%q\nENGINE_FLAGS=%q\nRUN_FLAGS=%q\n' "$engine" "$flags" "$run"
