#!/bin/sh
# Writes the HAProxy configuration from LISTEN and UPSTREAMS, then runs HAProxy in the foreground.
set -eu
servers="" i=0
for u in $UPSTREAMS; do
  i=$((i + 1))
  servers="$servers  server aquavis-$i $u proto h2 check inter 500ms fall 2 rise 2 resolvers stack init-addr last,libc,none on-marked-down shutdown-sessions\n"
done
sed -e "s/@LISTEN@/$LISTEN/" -e "s/@SERVERS@/$servers/" /etc/aquavis/haproxy.cfg.template \
  >/tmp/haproxy.cfg
exec haproxy -W -db -f /tmp/haproxy.cfg
