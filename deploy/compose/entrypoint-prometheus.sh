#!/bin/sh
# Writes the Prometheus configuration from TARGETS, then runs Prometheus on LISTEN.
set -eu
targets=""
for t in $TARGETS; do targets="$targets'$t', "; done
sed -e "s/@TARGETS@/${targets%, }/" /etc/aquavis/prometheus.yml.template >/tmp/prometheus.yml
exec prometheus --config.file=/tmp/prometheus.yml --storage.tsdb.path=/tmp/prometheus \
  --web.listen-address="$LISTEN"
