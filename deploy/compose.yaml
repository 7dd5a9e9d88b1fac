# The service as a stack on one machine: two aquavis-server replicas behind HAProxy (a gRPC
# balancer over HTTP/2 that balances each call, not each connection, and shuts the calls of a
# replica that stops answering its checks, so that they fail fast and are retried elsewhere),
# and Prometheus scraping every replica with the rules of deploy/prometheus/. The services talk
# over the stack's own network by name; only loopback ports are published (defaults below, each
# from the environment):
#   127.0.0.1:50050  the balancer            127.0.0.1:9090  Prometheus
#   127.0.0.1:50061, 50062  each replica's gRPC (the client library's round robin goes here)
#   127.0.0.1:9471, 9472    each replica's /metrics
# Run (podman-compose from Debian, or Docker Compose):
#   podman build -f deploy/container/Dockerfile -t localhost/aquavis-server:latest .   (once)
#   podman-compose -f deploy/compose.yaml up -d        # or: docker compose -f deploy/compose.yaml up -d
#   aquavis plan --server 127.0.0.1:50050 --request pillars.json       # through the balancer
#   curl -s '127.0.0.1:9090/api/v1/query?query=aquavis_build_info'    # Prometheus
# Where no registry is reachable, AQUAVIS_BASE_IMAGE=localhost/debian-minbase:bookworm (made by
# deploy/container/base.sh) is the base of the balancer's and Prometheus's images. With podman's
# CNI backend, name resolution between services needs Debian's
# golang-github-containernetworking-plugin-dnsname. deploy/compose/test.sh checks the stack.
x-aquavis: &aquavis
  image: ${AQUAVIS_IMAGE:-localhost/aquavis-server:latest}
  restart: unless-stopped
  # SIGTERM drains: in-flight calls get AQUAVIS_GRACE seconds; the stop timeout is above it.
  stop_signal: SIGTERM
  stop_grace_period: 15s
  environment:
    AQUAVIS_WORKERS: ${AQUAVIS_WORKERS:-1}
    AQUAVIS_GRACE: "10"

services:
  aquavis-1:
    <<: *aquavis
    ports:
      - 127.0.0.1:${AQUAVIS_PORT_1:-50061}:50051
      - 127.0.0.1:${AQUAVIS_METRICS_PORT_1:-9471}:9464
  aquavis-2:
    <<: *aquavis
    ports:
      - 127.0.0.1:${AQUAVIS_PORT_2:-50062}:50051
      - 127.0.0.1:${AQUAVIS_METRICS_PORT_2:-9472}:9464

  balancer:
    image: localhost/aquavis-balancer:latest
    build:
      context: compose
      dockerfile: haproxy.Dockerfile
      args:
        BASE: ${AQUAVIS_BASE_IMAGE:-debian:bookworm-slim}
    restart: unless-stopped
    depends_on: [aquavis-1, aquavis-2]
    environment:
      LISTEN: ":50050"
      UPSTREAMS: aquavis-1:50051 aquavis-2:50051
    ports:
      - 127.0.0.1:${AQUAVIS_BALANCER_PORT:-50050}:50050

  prometheus:
    image: localhost/aquavis-prometheus:latest
    build:
      context: .
      dockerfile: compose/prometheus.Dockerfile
      args:
        BASE: ${AQUAVIS_BASE_IMAGE:-debian:bookworm-slim}
    restart: unless-stopped
    depends_on: [aquavis-1, aquavis-2]
    environment:
      LISTEN: 0.0.0.0:9090
      TARGETS: aquavis-1:9464 aquavis-2:9464
    ports:
      - 127.0.0.1:${AQUAVIS_PROMETHEUS_PORT:-9090}:9090
