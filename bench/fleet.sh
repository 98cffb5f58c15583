#!/usr/bin/env bash
# The sharded-fleet benchmark (BENCHMARKS.md, "Sharded fleet"). Not a test.
# For each fleet size N (vehicles of 5 channels at 100 Hz from one fdi-sim, --history-depth 8)
# and each of ROUNDS interleaved rounds, three targets on the same fleet, D seconds each:
#   relay  fdi-bench-dds relay: the raw two-hop baseline (no FDI), one process, all N groups
#   fdi1   one fdi-service serving all N groups
#   fdi2   two fdi-services serving N/2 each (scripts/fleet-configs.sh, group filter on)
# Measured at one fdi-monitor (--json, every fdi/recovered): lost epochs = N x epochs sent -
# recovered messages received; p50/p99 of end_to_end_ns (the sample's write to the monitor's
# receipt); the targets' CPU (utime + stime from /proc/PID/stat) per group, in % of one core.
# Prints one line per (round, N, target), then the medians.
# usage: bench/fleet.sh BUILD_DIR [SIZES="10 20 50 100"] [ROUNDS=3] [DURATION_S=10]
#   FDI_BENCH_DOMAIN (113)
set -euo pipefail
B=$(cd "${1:-build/release}" && pwd)
SIZES=${2:-"10 20 50 100"}
ROUNDS=${3:-3}
D=${4:-10}
root=$(cd "$(dirname "$0")/.." && pwd)
DOMAIN=${FDI_BENCH_DOMAIN:-113}
W=$(mktemp -d)
HZ=$(getconf CLK_TCK)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done; sleep 1
            for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; rm -rf "$W"; }
trap cleanup EXIT
ticks() { awk '{print $14 + $15}' "/proc/$1/stat"; }

one() {  # ROUND N TARGET: one measured run, one result line
  local round=$1 n=$2 target=$3 dir="$W/n$2" cfg mon sim t0 t1 cpu=0 p recv sent
  pids=()
  case $target in
    relay) "$B/bin/fdi-bench-dds" relay --domain "$DOMAIN" --channels 5 & pids+=($!) ;;
    fdi1) "$B/bin/fdi-service" --config "$dir/one/service_1.yaml" --log-level warn 2>"$W/s.log" & pids+=($!) ;;
    fdi2) for k in 1 2; do "$B/bin/fdi-service" --config "$dir/two/service_$k.yaml" --log-level warn 2>"$W/s$k.log" & pids+=($!); done ;;
  esac
  "$B/bin/fdi-monitor" --domain "$DOMAIN" --json >"$W/mon.out" 2>/dev/null & mon=$!
  sleep 2
  t0=(); for p in "${pids[@]}"; do t0+=("$(ticks "$p")"); done
  "$B/bin/fdi-sim" --scenario "$dir/one/scenario.yaml" --domain "$DOMAIN" --wait-readers "${#pids[@]}" --history-depth 8 \
    --duration "$D" >"$W/sim.log" 2>&1
  sleep 0.5
  local i=0; for p in "${pids[@]}"; do cpu=$((cpu + $(ticks "$p") - t0[i])); i=$((i + 1)); done
  for p in "${pids[@]}"; do kill -INT "$p"; wait "$p" || true; done
  kill -INT "$mon"; wait "$mon" || true
  pids=()
  sent=$(sed -n 's/.*published \([0-9]*\) epochs.*/\1/p' "$W/sim.log")
  recv=$(grep -c '"type":"recovered"' "$W/mon.out" || true)
  { grep -o '"end_to_end_ns":[0-9-]*' "$W/mon.out" || true; } | cut -d: -f2 | sort -n >"$W/lat"
  local cnt; cnt=$(wc -l <"$W/lat")
  local p50=0 p99=0
  if [ "$cnt" -gt 0 ]; then
    p50=$(sed -n "$(((cnt * 50 + 99) / 100))p" "$W/lat"); p99=$(sed -n "$(((cnt * 99 + 99) / 100))p" "$W/lat")
  fi
  # fdi-monitor was seen to receive none of the relay's fdi/recovered (fdi-bench-dds drive does): no
  # loss or latency is made up from that, the relay's line says n/a (BENCHMARKS.md)
  if [ "$target" = relay ] && [ "$recv" = 0 ]; then
    awk -v r="$round" -v n="$n" -v s="$sent" -v cpu="$cpu" -v hz="$HZ" -v d="$D" 'BEGIN { printf "round=%d groups=%d target=relay epochs_sent=%d recovered=na lost=na p50_ms=na p99_ms=na cpu_pct_per_group=%.3f cpu_pct_total=%.1f\n", r, n, s, 100 * cpu / hz / d / n, 100 * cpu / hz / d }'
    return
  fi
  awk -v r="$round" -v n="$n" -v t="$target" -v s="$sent" -v rv="$recv" -v p50="$p50" -v p99="$p99" -v cpu="$cpu" -v hz="$HZ" -v d="$D" \
    'BEGIN { lost = n * s - rv; printf "round=%d groups=%d target=%s epochs_sent=%d recovered=%d lost=%d p50_ms=%.3f p99_ms=%.3f cpu_pct_per_group=%.3f cpu_pct_total=%.1f\n",
             r, n, t, s, rv, lost, p50 / 1e6, p99 / 1e6, 100 * cpu / hz / d / n, 100 * cpu / hz / d }'
}

echo "# bench/fleet.sh: sizes '$SIZES', $ROUNDS rounds, $D s each; $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(date -u +%FT%TZ)"
echo "# load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
for n in $SIZES; do
  bash "$root/scripts/fleet-configs.sh" --count "$n" --shards 1 --out "$W/n$n/one" --domain "$DOMAIN" --duration "$D" \
    --group-config "$root/configs/groups/aux_sensor.yaml" >/dev/null
  bash "$root/scripts/fleet-configs.sh" --count "$n" --shards 2 --out "$W/n$n/two" --domain "$DOMAIN" --duration "$D" \
    --group-config "$root/configs/groups/aux_sensor.yaml" >/dev/null
  sed -i 's/start_delay_s: 2.0/start_delay_s: 0.5/' "$W/n$n/one/scenario.yaml"
done
for round in $(seq 1 "$ROUNDS"); do
  for n in $SIZES; do
    for target in relay fdi1 fdi2; do one "$round" "$n" "$target" | tee -a "$W/results"; done
  done
  echo "# load average after round $round: $(cut -d' ' -f1-3 /proc/loadavg)"
done
echo "# medians over $ROUNDS rounds"
for n in $SIZES; do
  for target in relay fdi1 fdi2; do
    grep "groups=$n target=$target " "$W/results" | awk -v n="$n" -v t="$target" '
      function med(a, k,  i, j, x) { for (i = 2; i <= k; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
                                    return a[int((k + 1) / 2)] }
      { for (f = 1; f <= NF; f++) { split($f, kv, "="); v[kv[1], NR] = kv[2] } }
      END { for (r = 1; r <= NR; r++) { l[r] = v["lost", r]; p5[r] = v["p50_ms", r]; p9[r] = v["p99_ms", r]; c[r] = v["cpu_pct_per_group", r] }
            if (l[1] == "na") printf "median groups=%d target=%s lost=na p50_ms=na p99_ms=na cpu_pct_per_group=%.3f\n", n, t, med(c, NR)
            else printf "median groups=%d target=%s lost=%d p50_ms=%.3f p99_ms=%.3f cpu_pct_per_group=%.3f\n", n, t, med(l, NR), med(p5, NR), med(p9, NR), med(c, NR) }'
  done
done
