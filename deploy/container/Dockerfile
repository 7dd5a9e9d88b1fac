# The aquavis-server image. Multi-stage, so that Docker and podman users build it the same way:
#   podman build -f deploy/container/Dockerfile -t aquavis-server .        (or docker build ...)
# from the repository root. BASE is any Debian 12 image: debian:bookworm-slim from a registry, or
# the debootstrap image deploy/container/base.sh makes where no registry is reachable:
#   podman build --build-arg BASE=localhost/debian-minbase:bookworm ...
# Targets: `runtime` (the default, last): the project compiled in the `build` stage;
# `prebuilt`: the same runtime around an install tree already built on the host (the context's
# prebuilt/ directory, as `cmake --install BUILD --prefix CONTEXT/prebuilt` makes it), which is how
# the ctest builds an image without compiling the project a second time.
ARG BASE=debian:bookworm-slim

# ---- build: the -dev packages and the compiler, nothing of which reaches the runtime image -------
FROM ${BASE} AS build
# Slim bases drop /usr/share/man: the JDK that libpcl-dev pulls in (through VTK) needs man1 to
# install its alternatives.
RUN mkdir -p /usr/share/man/man1 \
 && apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      build-essential cmake ninja-build pkg-config git ca-certificates \
      libeigen3-dev libfcl-dev liboctomap-dev libccd-dev libpcl-dev coinor-libipopt-dev \
      libgrpc++-dev libprotobuf-dev protobuf-compiler protobuf-compiler-grpc grpc-proto \
      prometheus-cpp-dev \
 && rm -rf /var/lib/apt/lists/*
COPY . /src
RUN cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DAQUAVIS_BUILD_TESTS=OFF \
      -DAQUAVIS_BUILD_BENCH=OFF -DAQUAVIS_BUILD_MAN=OFF -DCMAKE_INSTALL_PREFIX=/opt/aquavis \
 && cmake --build /build \
 && cmake --install /build --strip

# ---- runtime-base: the runtime libraries of aquavis-server and aquavis-probe only ----------------
# (no PCL io, hence no VTK or Qt: the `aquavis` CLI, which reads PCD/PLY files, stays outside).
FROM ${BASE} AS runtime-base
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      libgrpc++1.51 libprotobuf32 coinor-libipopt1v5 libfcl0.7 liboctomap1.9 libccd2 \
      libpcl-common1.13 libpcl-filters1.13 libpcl-kdtree1.13 \
      libprometheus-cpp-core1.0 libprometheus-cpp-pull1.0 \
 && rm -rf /var/lib/apt/lists/* \
 && useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin aquavis
# Every flag comes from its environment variable (aquavis-server --help); these are the defaults
# a container wants: listen on all interfaces, metrics beside, drain within the stop timeout.
ENV AQUAVIS_LISTEN=0.0.0.0:50051 \
    AQUAVIS_METRICS_ADDRESS=0.0.0.0:9464 \
    AQUAVIS_GRACE=10 \
    PATH=/opt/aquavis/bin:/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
EXPOSE 50051 9464
USER 10001:10001
# SIGTERM drains (in-flight calls get AQUAVIS_GRACE seconds): stop with a timeout above it,
# `docker stop -t 15` / `podman stop -t 15` / compose `stop_grace_period: 15s`.
STOPSIGNAL SIGTERM
# aquavis-probe reads AQUAVIS_LISTEN (and AQUAVIS_PORT_FILE, for port 0), so the check follows
# the server's own configuration.
HEALTHCHECK --interval=10s --timeout=3s --start-period=30s --retries=3 \
  CMD ["/opt/aquavis/bin/aquavis-probe", "--quiet", "--timeout", "2"]
ENTRYPOINT ["/opt/aquavis/bin/aquavis-server"]

# ---- prebuilt: around an install tree from the host ----------------------------------------------
FROM runtime-base AS prebuilt
# Packages the host build needs besides (a sanitized build: its runtimes), one per line in
# prebuilt/extra-packages (may be empty). A file, not a build argument, so that the layer cache
# can never hand a sanitized build the layer of a plain one.
USER root
COPY prebuilt/extra-packages /tmp/extra-packages
RUN if [ -s /tmp/extra-packages ]; then \
      apt-get update \
      && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
           $(cat /tmp/extra-packages) \
      && rm -rf /var/lib/apt/lists/*; \
    fi \
 && rm /tmp/extra-packages
USER 10001:10001
COPY prebuilt/bin/aquavis-server prebuilt/bin/aquavis-probe /opt/aquavis/bin/
COPY prebuilt/lib/ /opt/aquavis/lib/

# ---- runtime (default) ---------------------------------------------------------------------------
FROM runtime-base AS runtime
COPY --from=build /opt/aquavis/bin/aquavis-server /opt/aquavis/bin/aquavis-probe /opt/aquavis/bin/
COPY --from=build /opt/aquavis/lib/ /opt/aquavis/lib/
