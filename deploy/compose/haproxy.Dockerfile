# The gRPC balancer of deploy/compose.yaml: HAProxy over HTTP/2 (Debian's package), configured
# from the environment (LISTEN: [address]:port, UPSTREAMS: space-separated host:port) by entrypoint-haproxy.sh.
ARG BASE=debian:bookworm-slim
FROM ${BASE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends haproxy \
 && rm -rf /var/lib/apt/lists/*
COPY haproxy.cfg.template entrypoint-haproxy.sh /etc/aquavis/
STOPSIGNAL SIGUSR1
ENTRYPOINT ["/bin/sh", "/etc/aquavis/entrypoint-haproxy.sh"]
