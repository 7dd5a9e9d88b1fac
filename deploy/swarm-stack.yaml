# The stack on Docker's swarm mode (one machine here; more with `docker swarm join`), on the host
# network: each replica of the one aquavis service on its own ports through the {{.Task.Slot}}
# template (slot 1: gRPC 127.0.0.1:50061, metrics 9471; slot 2: 50062, 9472), HAProxy on
# 127.0.0.1:50050 in front, Prometheus on 127.0.0.1:9090. A task that dies is replaced by the
# swarm in the same slot (so on the same ports); `docker service update --force` rolls the
# replicas one at a time, each drained by SIGTERM within stop_grace_period.
#   docker stack deploy -c deploy/swarm-stack.yaml aquavis
#   aquavis plan --server 127.0.0.1:50050 --request pillars.json
# The images: localhost/aquavis-server:latest (deploy/container), and the balancer and
# Prometheus images that deploy/compose.yaml builds (`podman-compose build`, then
# `podman save IMAGE | docker load` where the two engines share a machine).
# deploy/swarm/test.sh deploys it, kills a task and rolls an update under load.
version: "3.8"
services:
  aquavis:
    image: ${AQUAVIS_IMAGE:-localhost/aquavis-server:latest}
    networks: [hostnet]
    environment:
      AQUAVIS_LISTEN: "127.0.0.1:${AQUAVIS_GRPC_PREFIX:-5006}{{.Task.Slot}}"
      AQUAVIS_METRICS_ADDRESS: "127.0.0.1:${AQUAVIS_METRICS_PREFIX:-947}{{.Task.Slot}}"
      AQUAVIS_WORKERS: "${AQUAVIS_WORKERS:-1}"
      AQUAVIS_GRACE: "10"
    stop_signal: SIGTERM
    stop_grace_period: 15s
    # The image's HEALTHCHECK (aquavis-probe on AQUAVIS_LISTEN) gates each task's start.
    healthcheck:
      interval: 2s
      timeout: 2s
      retries: 3
      start_period: 30s
    deploy:
      replicas: 2
      restart_policy: {condition: any, delay: 1s}
      update_config: {parallelism: 1, delay: 2s, order: stop-first, failure_action: rollback,
                      monitor: 5s}
      rollback_config: {parallelism: 1, order: stop-first}
  balancer:
    image: localhost/aquavis-balancer:latest
    networks: [hostnet]
    environment:
      LISTEN: "127.0.0.1:${AQUAVIS_BALANCER_PORT:-50050}"
      UPSTREAMS: "127.0.0.1:${AQUAVIS_GRPC_PREFIX:-5006}1 127.0.0.1:${AQUAVIS_GRPC_PREFIX:-5006}2"
    deploy:
      replicas: 1
      restart_policy: {condition: any, delay: 1s}
  prometheus:
    image: localhost/aquavis-prometheus:latest
    networks: [hostnet]
    environment:
      LISTEN: "127.0.0.1:${AQUAVIS_PROMETHEUS_PORT:-9090}"
      TARGETS: "127.0.0.1:${AQUAVIS_METRICS_PREFIX:-947}1 127.0.0.1:${AQUAVIS_METRICS_PREFIX:-947}2"
    deploy:
      replicas: 1
networks:
  hostnet:
    external: true
    name: host
