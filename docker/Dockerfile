# colimpact service image.  From the repository root:
#   docker build -t colimpact -f docker/Dockerfile .
#   docker run -d -p 8080:8080 -v colimpact-data:/data colimpact
#   curl -s localhost:8080/healthz
#
# The build steps are the Makefile's (make deps, make all), so running them
# outside Docker -- tests/integration/test_docker.py checks that they exist
# and that the runtime packages below provide every library the binary links
# -- keeps this file honest.

FROM debian:bookworm-slim AS build
WORKDIR /src
COPY Makefile ./
COPY core/ core/
COPY server/ server/
COPY tests/ tests/
COPY bench/ bench/
COPY api/ api/
RUN apt-get update && apt-get install -y --no-install-recommends make
RUN make deps
RUN make all

FROM debian:bookworm-slim
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libcjson1 libgsl27 libgslcblas0 libmicrohttpd12 libsqlite3-0 libzstd1 zlib1g \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --home-dir /data --shell /usr/sbin/nologin colimpact \
 && mkdir -p /data && chown colimpact /data
COPY --from=build /src/build/colimpact /usr/local/bin/colimpact
USER colimpact
WORKDIR /data
VOLUME /data
EXPOSE 8080
# No curl in the slim image: bash's /dev/tcp asks /healthz.
HEALTHCHECK --interval=30s --timeout=3s --start-period=5s --retries=3 \
  CMD bash -c 'exec 3<>/dev/tcp/127.0.0.1/8080 && printf "GET /healthz HTTP/1.0\r\n\r\n" >&3 && grep -q "\"ok\"" <&3'
ENTRYPOINT ["/usr/local/bin/colimpact"]
CMD ["serve", "--bind", "0.0.0.0", "--port", "8080", "--db", "/data/colimpact.db"]
