# syntax=docker/dockerfile:1
# The cmaps image: cmaps-server (the entrypoint) and the cmaps CLI (the sharded build
# Jobs run `cmaps build --stage ...` from the same image). Build from the repository
# root:  docker build -f deploy/Dockerfile -t cmaps:0.1.0 .   (docs/DEPLOY.md)
#
# No HEALTHCHECK: Kubernetes probes the server with native gRPC health probes
# (grpc.health.v1), and a Docker HEALTHCHECK would need a probe binary in the image.

# --- build: the project's own setup.sh installs the Debian packages and builds. ---
FROM debian:bookworm AS build
WORKDIR /src
COPY . .
# Tests and benchmarks are not built: the image needs the two programs only.
RUN bash setup.sh -DCMAPS_BUILD_TESTS=OFF -DCMAPS_BUILD_BENCH=OFF \
    && strip build/bin/cmaps-server build/bin/cmaps

# --- runtime: Debian slim with exactly the runtime libraries. ---
FROM debian:bookworm-slim AS runtime
# The Debian packages that own the shared objects `ldd` lists for cmaps-server and
# cmaps, no more, no fewer: tests/deploy/cross_file.test.mjs compares this list with
# ldd + dpkg -S on the binaries that CI builds, so the image cannot miss a library.
RUN apt-get update \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
       libabsl20220623 libc-ares2 libc6 libgcc-s1 libgomp1 libgrpc++1.51 libgrpc29 \
       libprotobuf32 libre2-9 libssl3 libstdc++6 zlib1g \
    && rm -rf /var/lib/apt/lists/*
# A fixed non-root uid/gid (10001), so volumes and Kubernetes' runAsUser / fsGroup can
# name it; /data is the data directory and belongs to it.
RUN groupadd --system --gid 10001 cmaps \
    && useradd --system --uid 10001 --gid 10001 --home-dir /data --no-create-home \
       --shell /usr/sbin/nologin cmaps \
    && mkdir -p /data /etc/cmaps \
    && chown 10001:10001 /data
COPY --from=build /src/build/bin/cmaps-server /src/build/bin/cmaps /usr/local/bin/
COPY deploy/server.flags /etc/cmaps/server.flags
USER 10001:10001
WORKDIR /data
VOLUME /data
EXPOSE 50051
# cmaps-server takes SIGTERM itself (sigwait on a blocked signal works as PID 1): health
# turns NOT_SERVING, in-flight RPCs get --grace_seconds, then it exits 0.
ENTRYPOINT ["/usr/local/bin/cmaps-server"]
CMD ["--flagfile=/etc/cmaps/server.flags"]
