# Prometheus of deploy/compose.yaml (Debian's package), scraping TARGETS (space-separated
# host:port) every 5 s with the rules of deploy/prometheus/rules.yml.
ARG BASE=debian:bookworm-slim
FROM ${BASE}
RUN apt-get update \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends prometheus \
 && rm -rf /var/lib/apt/lists/*
COPY prometheus/rules.yml compose/prometheus.yml.template compose/entrypoint-prometheus.sh /etc/aquavis/
ENTRYPOINT ["/bin/sh", "/etc/aquavis/entrypoint-prometheus.sh"]
