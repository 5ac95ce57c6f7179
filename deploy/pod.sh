#!/usr/bin/env bash
# pod.sh - the cluster of `make cluster` as a podman pod, with the service
# image: the pod's containers share one network namespace, so the instances
# listen on the pod's loopback ports 18081..18083 and HAProxy runs
# deploy/haproxy.cfg with its defaults, unchanged (COLIMPACT_LB_BIND
# 127.0.0.1:18080 -> 0.0.0.0 here, published on the host's 127.0.0.1).
#
#   deploy/pod.sh up      create the pod colimpact-cluster and start it
#   deploy/pod.sh down    stop and remove it (the cache volumes are kept)
#
# Environment: COLIMPACT_IMAGE (colimpact:latest: podman build -t colimpact
# -f docker/Dockerfile . or make image), HAPROXY_IMAGE (haproxy:2.6).  Not
# run by the tests (no container engine in CI); tests/integration/
# test_cluster.py runs the same haproxy.cfg on loopback.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
image=${COLIMPACT_IMAGE:-colimpact:latest}
haproxy_image=${HAPROXY_IMAGE:-haproxy:2.6}
pod=colimpact-cluster

up() {
    podman pod create --name "$pod" -p 127.0.0.1:18080:18080 -p 127.0.0.1:18090:18090
    for i in 1 2 3; do
        podman volume exists "$pod-cache$i" || podman volume create "$pod-cache$i" >/dev/null
        # --no-healthcheck: the image's HEALTHCHECK asks port 8080, which no
        # instance of the pod listens on; HAProxy checks each one's /healthz.
        podman run -d --pod "$pod" --name "$pod-s$i" --no-healthcheck -v "$pod-cache$i:/data" "$image" \
            serve --bind 127.0.0.1 --port "1808$i" --db /data/colimpact.db
    done
    podman run -d --pod "$pod" --name "$pod-haproxy" \
        -v "$here/haproxy.cfg:/usr/local/etc/haproxy/haproxy.cfg:ro,Z" \
        -e COLIMPACT_LB_BIND=0.0.0.0:18080 -e COLIMPACT_LB_STATS=0.0.0.0:18090 -e COLIMPACT_LB_RUN=/tmp \
        "$haproxy_image" haproxy -db -f /usr/local/etc/haproxy/haproxy.cfg
    echo "pod $pod: http://127.0.0.1:18080 (stats http://127.0.0.1:18090/); $0 down stops it"
}

down() {
    podman pod rm -f "$pod"
}

case "${1:-}" in
up) up ;;
down) down ;;
*)
    echo "usage: $0 up|down" >&2
    exit 2
    ;;
esac
