# Sourced by the scripts that need an aquavis-server on loopback for the duration of a job.
# start_server SERVER_BINARY WORK_DIR [FLAGS...]: starts it on 127.0.0.1:0 (metrics off), waits
# until it serves, sets $server (its pid) and $port, and stops it when the calling shell exits.
start_server() {
  local bin=$1 dir=$2
  shift 2
  "$bin" --listen 127.0.0.1:0 --metrics-address off --port-file "$dir/ports" "$@" \
    2>"$dir/server.log" &
  server=$!
  trap 'kill -TERM $server 2>/dev/null || true; wait $server 2>/dev/null || true' EXIT
  for _ in $(seq 600); do grep -q '"serving:' "$dir/server.log" 2>/dev/null && break; sleep 0.1; done
  port=$(awk '/grpc_port/ {print $2}' "$dir/ports")
}
