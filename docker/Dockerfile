# colimpact image.  Build from the repository root:
#   docker build -t colimpact -f docker/Dockerfile .
#   docker run --rm -i colimpact solve - < api/examples/solve_first_order.json
#
# Stage 1 builds with the -dev packages and runs the test suite; stage 2 keeps
# only the binary and its three runtime libraries (Debian 12 names, checked
# with apt-cache and `ldd build/colimpact`).

FROM debian:bookworm-slim AS build
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      gcc libc6-dev make pkg-config libcjson-dev libgsl-dev libcriterion-dev \
 && rm -rf /var/lib/apt/lists/*
WORKDIR /src
COPY Makefile ./
COPY core/ core/
COPY server/ server/
COPY tests/ tests/
COPY bench/ bench/
COPY api/ api/
RUN make all && make check

FROM debian:bookworm-slim
# The HTTP server (`colimpact serve`, a later issue) will also need
# libmicrohttpd12 and libsqlite3-0 here, an EXPOSE 8080 and a CMD that
# starts it bound to 0.0.0.0; until then the image runs the command line.
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libcjson1 libgsl27 libgslcblas0 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --no-create-home --shell /usr/sbin/nologin colimpact
COPY --from=build /src/build/colimpact /usr/local/bin/colimpact
USER colimpact
ENTRYPOINT ["/usr/local/bin/colimpact"]
CMD ["--version"]
