#!/usr/bin/env bash
# End-to-end DDS benchmark: latency at 100 Hz and 1 kHz and the highest sustained epoch rate
# with zero lost epochs, for fdi-service and for the raw two-hop relay baseline, in one run.
# usage: bench/run_dds_bench.sh BUILD_DIR [SUSTAIN_S=60] [RATES="2000 5000 8000 10000"]
#   FDI_BENCH_LATENCY_REPS=N  latency repetitions per rate (default 3; 0 = sustained rates only)
set -euo pipefail
B=$(cd "${1:-build/release}" && pwd)
SUSTAIN=${2:-60}
RATES=${3:-"2000 5000 8000 10000"}
root=$(cd "$(dirname "$0")/.." && pwd)
DOMAIN=${FDI_BENCH_DOMAIN:-201}
W=$(mktemp -d)
pid=""
cleanup() { [ -n "$pid" ] && kill -INT "$pid" 2>/dev/null && wait "$pid" 2>/dev/null; rm -rf "$W"; }
trap cleanup EXIT
cat >"$W/service.yaml" <<YAML
service:
  name: bench-service
  log_level: warn
  heartbeat_ms: 1000
  deadline_ms: 1000
  alignment: {buffer_epochs: 256, timeout_ms: 50}
  groups:
    - {id: bench, quantity: angular_rate, config: $root/configs/groups/five_principal.yaml}
YAML
start_target() {  # service | relay
  if [ "$1" = service ]; then "$B/bin/fdi-service" --config "$W/service.yaml" --domain "$DOMAIN" 2>"$W/service.log" &
  else "$B/bin/fdi-bench-dds" relay --domain "$DOMAIN" --channels 5 &
  fi
  pid=$!
  sleep 1
}
stop_target() { kill -INT "$pid"; wait "$pid" || true; pid=""; }
run() {  # TARGET RATE DURATION
  start_target "$1"
  echo "$1 $("$B/bin/fdi-bench-dds" drive --domain "$DOMAIN" --rate "$2" --duration "$3" --channels 5)"
  stop_target
}
echo "# latency (20 s each), then sustained rate ($SUSTAIN s each); $(nproc) cores, $(date -u +%F)"
for rate in 100 1000; do
  for ((rep = 1; rep <= ${FDI_BENCH_LATENCY_REPS:-3}; ++rep)); do
    run relay "$rate" 20
    run service "$rate" 20
  done
done
for rate in $RATES; do
  run relay "$rate" "$SUSTAIN"
  run service "$rate" "$SUSTAIN"
done
