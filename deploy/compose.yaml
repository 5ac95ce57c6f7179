# deploy/compose.yaml - the cluster of `make cluster` with the service image:
# three instances, each with its own cache volume, and HAProxy in front with
# deploy/haproxy.cfg (the same file, its addresses from the environment).
#
#   docker build -t colimpact -f docker/Dockerfile .     (or make image)
#   docker compose -f deploy/compose.yaml up -d           (or podman compose)
#   curl -s localhost:18080/healthz; curl -s localhost:18090/   (stats)
#   docker compose -f deploy/compose.yaml down            (volumes kept)
#
# COLIMPACT_IMAGE picks another image (default colimpact:latest).  Published
# on 127.0.0.1 only: the service on 18080, HAProxy's stats on 18090; the
# instances are reached through HAProxy alone.  HAProxy waits for the
# instances' HEALTHCHECK (docker/Dockerfile) before it starts, so that it
# resolves their names.  Not run by the tests (no container engine in CI):
# tests/integration/test_cluster.py runs the same haproxy.cfg on loopback.
name: colimpact

x-instance: &instance
  image: ${COLIMPACT_IMAGE:-colimpact:latest}
  # The image's own command, spelled out: every instance on 8080 in its own
  # container, its cache in its volume.
  command: ["serve", "--bind", "0.0.0.0", "--port", "8080", "--db", "/data/colimpact.db"]
  restart: unless-stopped

services:
  s1:
    <<: *instance
    volumes: ["cache1:/data"]
  s2:
    <<: *instance
    volumes: ["cache2:/data"]
  s3:
    <<: *instance
    volumes: ["cache3:/data"]
  haproxy:
    # The official image of the same HAProxy branch as Debian 12's (2.6).
    image: haproxy:2.6
    command: ["haproxy", "-db", "-f", "/usr/local/etc/haproxy/haproxy.cfg"]
    volumes: ["./haproxy.cfg:/usr/local/etc/haproxy/haproxy.cfg:ro"]
    environment:
      COLIMPACT_LB_BIND: "0.0.0.0:18080"
      COLIMPACT_LB_STATS: "0.0.0.0:18090"
      COLIMPACT_LB_RUN: "/tmp"
      COLIMPACT_S1: "s1:8080"
      COLIMPACT_S2: "s2:8080"
      COLIMPACT_S3: "s3:8080"
    ports: ["127.0.0.1:18080:18080", "127.0.0.1:18090:18090"]
    depends_on:
      s1: {condition: service_healthy}
      s2: {condition: service_healthy}
      s3: {condition: service_healthy}
    restart: unless-stopped

volumes:
  cache1:
  cache2:
  cache3:
