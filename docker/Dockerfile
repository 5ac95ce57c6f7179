# colimpact service image.  From the repository root:
#   make image                      (podman --format docker, or docker)
#   podman run -d -p 9123:9123 -e COLIMPACT_PORT=9123 -v colimpact-data:/data colimpact
#   curl -s localhost:9123/healthz
#
# BASE is a Debian 12 root: by default the one `make image` makes from
# Debian's packages (debootstrap --variant=minbase, then `podman import`),
# since no registry need be reachable; with one, pass
#   --build-arg BASE=debian:bookworm-slim
# podman must build with --format docker: its default (OCI) format has no
# HEALTHCHECK and drops it.
#
# The build steps are the Makefile's (make deps, make all), so running them
# outside a container -- tests/integration/test_docker.py checks that they
# exist and that the runtime packages below provide every library the binary
# links -- keeps this file honest; tests/integration/test_image.py builds
# and runs the image.

ARG BASE=localhost/colimpact-base:bookworm

FROM ${BASE} AS build
WORKDIR /src
# The packages first, from the Makefile alone: a change of the sources
# builds again from the layer after them.
COPY Makefile ./
RUN apt-get update && apt-get install -y --no-install-recommends make
RUN make deps
COPY include/ include/
COPY core/ core/
COPY server/ server/
COPY tests/ tests/
COPY bench/ bench/
COPY figures/ figures/
COPY api/ api/
RUN make all

FROM ${BASE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libcjson1 libgsl27 libgslcblas0 libmicrohttpd12 libsqlite3-0 libzstd1 zlib1g \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb /var/cache/apt/*.bin \
 && useradd --system --home-dir /data --shell /usr/sbin/nologin colimpact \
 && mkdir -p /data && chown colimpact /data
COPY --from=build /src/build/colimpact /usr/local/bin/colimpact
# The server reads these (a flag would win over them): run the image with
# -e COLIMPACT_PORT=N to serve, and be health-checked, on port N.
ENV COLIMPACT_PORT=8080 COLIMPACT_BIND=0.0.0.0 COLIMPACT_DB=/data/colimpact.db
USER colimpact
WORKDIR /data
VOLUME /data
EXPOSE 8080
# No curl in the image: bash's /dev/tcp asks /healthz on the port the server
# was given (the container's COLIMPACT_PORT, not a fixed 8080), and only a
# 200 status line with the service's {"status":"ok"} passes.
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s --retries=3 \
  CMD bash -c 'exec 3<>/dev/tcp/127.0.0.1/${COLIMPACT_PORT:-8080} && printf "GET /healthz HTTP/1.0\r\nHost: localhost\r\n\r\n" >&3 && IFS= read -r s <&3 && [[ $s == "HTTP/1."?" 200 "* ]] && grep -q "{\"status\":\"ok\"}" <&3'
ENTRYPOINT ["/usr/local/bin/colimpact"]
CMD ["serve"]
