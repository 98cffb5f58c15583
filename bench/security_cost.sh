#!/usr/bin/env bash
# The cost of DDS Security: fdi-service's end-to-end latency (p50/p99) and
# its highest zero-loss epoch rate with security off and on, interleaved in one run (rounds
# alternate the order: off/on, on/off, ...), then the medians per mode and the on/off ratios.
# A benchmark, not a test. It makes its own PKI (scripts/make-pki.sh) in a temporary folder.
# usage: bench/security_cost.sh BUILD_DIR [ROUNDS=3] [LATENCY_S=15] [SUSTAIN_S=20] [MAX_HZ=8000] [STEP_HZ=250]
#   FDI_BENCH_DOMAIN  DDS domain (default 227)
# Per round and mode: latency at 100 Hz and 1 kHz (LATENCY_S each), then a bisection of the
# highest rate with zero lost epochs in SUSTAIN_S, between 0 and MAX_HZ (taken as too fast), to
# STEP_HZ (5 runs with the defaults).
# Each run starts a fresh fdi-service. Roles: the service's identity for fdi-service, the
# sensor's for the driver's sample writer, the monitor's for its fdi/recovered reader.
set -euo pipefail
B=$(cd "${1:-build/release}" && pwd)
ROUNDS=${2:-3}
LAT_S=${3:-15}
SUSTAIN=${4:-20}
MAX_HZ=${5:-8000}
STEP_HZ=${6:-250}
root=$(cd "$(dirname "$0")/.." && pwd)
DOMAIN=${FDI_BENCH_DOMAIN:-227}
W=$(mktemp -d)
pid=""
cleanup() {
  if [ -n "$pid" ]; then kill -INT "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true; fi
  rm -rf "$W"
}
trap cleanup EXIT
bash "$root/scripts/make-pki.sh" "$W/pki" --domain "$DOMAIN" >"$W/pki.log" 2>&1 || { cat "$W/pki.log"; exit 1; }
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

security_args() {  # MODE ROLE: the --security option of a process, or nothing
  [ "$1" = on ] && echo "--security $W/pki/$2.yaml"
}
start_service() {  # MODE
  # shellcheck disable=SC2046
  "$B/bin/fdi-service" --config "$W/service.yaml" --domain "$DOMAIN" $(security_args "$1" service) 2>>"$W/service.log" &
  pid=$!
  sleep 1.5  # up and discoverable (authentication takes longer than plain discovery)
}
stop_service() { kill -INT "$pid"; wait "$pid" || true; pid=""; }
drive() {  # MODE RATE DURATION: one result line (a run that gives none is tried once more)
  local extra="" out="" try
  [ "$1" = on ] && extra="--security $W/pki/sensor.yaml --reader-security $W/pki/monitor.yaml"
  for try in 1 2; do
    start_service "$1"
    # shellcheck disable=SC2086
    out=$("$B/bin/fdi-bench-dds" drive --domain "$DOMAIN" --rate "$2" --duration "$3" --channels 5 $extra 2>>"$W/driver.log" |
      grep '^rate_hz=' || true)
    stop_service
    [ -n "$out" ] && break
    echo "# security $1 at $2 Hz: no result (try $try; driver.log: $(tail -n 1 "$W/driver.log"))" >&2
  done
  echo "$out"
}
val() { sed -n "s/.* $1=\([0-9.]*\).*/\1/p" <<<"$2"; }  # KEY LINE
median() { sort -g | awk '{v[NR] = $1} END {if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }

echo "# security cost: $ROUNDS rounds, latency ${LAT_S} s per rate, zero-loss bisection 0..$MAX_HZ Hz to $STEP_HZ Hz, ${SUSTAIN} s each; $(nproc) cores, $(date -u +%FT%TZ)"
: >"$W/results"
for ((r = 1; r <= ROUNDS; ++r)); do
  if ((r % 2)); then modes="off on"; else modes="on off"; fi
  for mode in $modes; do
    for rate in 100 1000; do
      line=$(drive "$mode" "$rate" "$LAT_S")
      echo "round $r security $mode latency $line"
      echo "lat $mode $rate $(val p50_us "$line") $(val p99_us "$line") $(val lost "$line")" >>"$W/results"
    done
    lo=0 hi=$MAX_HZ
    while ((hi - lo > STEP_HZ)); do
      rate=$(( (lo + hi) / 2 / STEP_HZ * STEP_HZ ))
      ((rate > lo)) || rate=$((lo + STEP_HZ))
      line=$(drive "$mode" "$rate" "$SUSTAIN")
      echo "round $r security $mode sustain $line"
      [ -n "$line" ] || { echo "# no result twice at $rate Hz: taken as a loss" >&2; hi=$rate; continue; }
      if [ "$(val lost "$line")" = 0 ] && [ "$(val measured "$line")" -gt 0 ]; then lo=$rate; else hi=$rate; fi
    done
    best=$lo
    echo "round $r security $mode: highest zero-loss rate $best Hz"
    echo "zl $mode $best" >>"$W/results"
  done
done

echo "# medians over $ROUNDS rounds (p50 / p99 in us, rate in Hz) and on/off ratios"
for rate in 100 1000; do
  for q in 4 5; do  # p50, p99
    name=$([ "$q" = 4 ] && echo p50 || echo p99)
    off=$(awk -v r="$rate" -v q="$q" '$1 == "lat" && $2 == "off" && $3 == r {print $q}' "$W/results" | median)
    on=$(awk -v r="$rate" -v q="$q" '$1 == "lat" && $2 == "on" && $3 == r {print $q}' "$W/results" | median)
    echo "latency ${rate} Hz ${name}: off $off us, on $on us, on/off $(awk -v a="$on" -v b="$off" 'BEGIN {printf "%.2f", a / b}')"
  done
done
off=$(awk '$1 == "zl" && $2 == "off" {print $3}' "$W/results" | median)
on=$(awk '$1 == "zl" && $2 == "on" {print $3}' "$W/results" | median)
echo "highest zero-loss rate: off $off Hz, on $on Hz, on/off $(awk -v a="$on" -v b="$off" 'BEGIN {if (b > 0) printf "%.2f", a / b; else print "n/a"}')"
if grep -qiE "error|refused" "$W/service.log"; then
  echo "# service log (errors):"
  grep -iE "error|refused" "$W/service.log" | sort | uniq -c | sort -rn | head -n 5 || true
fi
