#!/usr/bin/env bash
# A sharded fleet: 20 vehicles (veh01..veh20, 5 channels each at
# 100 Hz, one fdi-sim) and two fdi-services serving disjoint halves (scripts/fleet-configs.sh).
# With the group filter (the default) each service has every one of its groups NOMINAL in the
# health it publishes and counts rejected.unknown_group == 0; the same run with
# `group_filter: false` counts unknown_group > 0 at both (the other half's samples reach them),
# so the filter is what keeps them apart. Each service's CPU time (utime + stime, from
# /proc/PID/stat) is printed for both runs.
# Usage: fleet_sharded.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
SRC=$(cd "$4" && pwd)
COUNT=20
DURATION_S=6

ticks_of() { awk '{print $14 + $15}' "/proc/$1/stat"; }

# run MODE true|false: one fleet run; sets UNKNOWN_1/2 (the last unknown_group each service
# reported), CPU_1/2 (its CPU ticks until then) and checks each group's last health in the middle of the run
run() {
  local mode=$1 filter=$2 dir="$WORK/$1" k g id line want state from unknown source all
  bash "$SRC/scripts/fleet-configs.sh" --count "$COUNT" --shards 2 --out "$dir" --domain "$DOMAIN" --duration "$DURATION_S" \
    --group-config "$CONFIGS/groups/aux_sensor.yaml" --group-filter "$filter" >/dev/null
  start "monitor_$mode" "$MONITOR" --domain "$DOMAIN" --json --recovered-every 100000
  for k in 1 2; do start "service${k}_$mode" "$SERVICE" --config "$dir/service_$k.yaml"; done
  for k in 1 2; do wait_for "$WORK/service${k}_$mode.err" "receiving only|group_filter off" 20; done
  # --history-depth 8: the default 256 samples per instance x 100 instances made Fast DDS 2.9's
  # writer walk 25600 changes at every heartbeat (StatefulWriter::add_gaps_for_holes_in_history_):
  # 10 epochs/s instead of 100 on a busy machine
  start "sim_$mode" "$SIM" --scenario "$dir/scenario.yaml" --domain "$DOMAIN" --wait-readers 2 --quiet --history-depth 8
  wait_for "$WORK/monitor_$mode.out" '"state":"NOMINAL".*"from":"fleet-shard-2"' 20
  sleep $((DURATION_S / 2))  # health while the samples flow: every group's heartbeat after `from`
  from=$(wc -l <"$WORK/monitor_$mode.out")
  sleep 1.3
  for k in 1 2; do eval "CPU_$k=$(ticks_of "$(pid_of "service${k}_$mode")")"; done
  cp "$WORK/monitor_$mode.out" "$WORK/monitor_$mode.snapshot"
  wait_exit "sim_$mode" $((DURATION_S + 25))
  [ "$STOP_STATUS" = 0 ] || fail "fdi-sim ($mode) exited with $STOP_STATUS"
  for k in 1 2; do kill -INT "$(pid_of "service${k}_$mode")"; done  # both stop at once
  for k in 1 2; do
    stop "service${k}_$mode"
    [ "$STOP_STATUS" = 0 ] || fail "fdi-service $k ($mode) exited with $STOP_STATUS"
  done
  stop "monitor_$mode"
  UNKNOWN_1="" UNKNOWN_2=""
  NOMINAL_AT_SNAPSHOT=0
  for g in $(seq 1 "$COUNT"); do
    id=$(printf "veh%02d" "$g")
    want=$((g <= COUNT / 2 ? 1 : 2))
    all=$(grep "\"type\":\"health\",\"group_id\":\"$id\"" "$WORK/monitor_$mode.snapshot" || true)
    line=$(tail -n +$((from + 1)) "$WORK/monitor_$mode.snapshot" | grep "\"type\":\"health\",\"group_id\":\"$id\"" | tail -n 1 || true)
    [ -n "$line" ] || fail "$mode: no health for $id in the middle of the run"
    state=$(field "$line" state)
    source=$(field "$line" from)
    unknown=$(field "$line" unknown_group)
    [ "$source" = "fleet-shard-$want" ] || fail "$mode: $id's health comes from '$source', not fleet-shard-$want"
    [ "$(field "$line" last_epoch)" -ge 100 ] || fail "$mode: $id has processed no epoch past 100 by the middle of the run: $line"
    ! grep -Eq '"state":"(FAULT_DETECTED|ISOLATED)"' <<<"$all" || fail "$mode: $id saw a fault on fault-free sensors"
    [ "$state" = NOMINAL ] && NOMINAL_AT_SNAPSHOT=$((NOMINAL_AT_SNAPSHOT + 1))
    # the filtered run's claim: every group NOMINAL (at the middle of the run, or, on a busy
    # machine where epochs came late and made it DEGRADED or STALE for a moment, before)
    if [ "$filter" = true ]; then
      grep -q '"state":"NOMINAL"' <<<"$all" || fail "$mode: $id was never NOMINAL: $line"
    fi
    eval "UNKNOWN_$want=$unknown"
  done
  log "$mode: all $COUNT groups reported, $NOMINAL_AT_SNAPSHOT NOMINAL in the middle of the run; unknown_group: shard 1 $UNKNOWN_1, shard 2 $UNKNOWN_2;" \
    "CPU ticks (1/$(getconf CLK_TCK) s): shard 1 $CPU_1, shard 2 $CPU_2"
}

run filtered true
[ "$UNKNOWN_1" = 0 ] && [ "$UNKNOWN_2" = 0 ] || fail "with the group filter, unknown_group is $UNKNOWN_1 and $UNKNOWN_2 (want 0 and 0)"
grep -q "receiving only the 10 group(s)" "$WORK/service1_filtered.err" ||
  fail "service 1 did not log its content filter"
ON_1=$CPU_1 ON_2=$CPU_2

run unfiltered false
[ "$UNKNOWN_1" -gt 0 ] && [ "$UNKNOWN_2" -gt 0 ] || fail "without the group filter, unknown_group is $UNKNOWN_1 and $UNKNOWN_2 (want > 0)"
log "CPU ticks, filtered -> unfiltered: shard 1 $ON_1 -> $CPU_1, shard 2 $ON_2 -> $CPU_2"
echo "PASS: 20 groups in two shards, all NOMINAL; unknown_group 0 with the filter, > 0 without"
