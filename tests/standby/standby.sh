#!/usr/bin/env bash
# Hot standby (docs/service.md, "Hot standby"). GIVEN two fdi-service instances on the same
# group, 'primary' (ownership strength 20) and 'standby' (10), a monitor, and gyro sensor 3
# isolated after a step (latched). WHEN the primary is SIGKILLed (MODE kill) or SIGSTOPped
# (MODE stop, a hung process), THEN the monitor keeps receiving health, now from the standby,
# within the health deadline (2 x heartbeat), the isolation made before the failover is still
# reported after it, and the gap in fdi/recovered is measured. WHEN the primary comes back
# (restarted with its state directory, or SIGCONT: it joins again with a new participant), THEN it takes over again once, without a
# flap: every health the monitor gets says ISOLATED with channel 2 isolated, and the writer
# switches from standby to primary exactly once.
# OWNERSHIP: the instances' output_ownership, shared (only the owner writes; the monitor reads
# with default, SHARED ownership) or exclusive (both write; DDS arbitrates for an EXCLUSIVE
# monitor). Either way the monitor must see one stream that switches writer once each way.
# usage: standby.sh BUILD_DIR CONFIG_DIR DOMAIN MODE [shared|exclusive]
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
MODE=$4
OWNERSHIP=${5:-shared}
GROUP="$CONFIGS/groups/aux_sensor.yaml"
HEARTBEAT_MS=500
instance_config() {  # instance_config FILE NAME STRENGTH
  service_config "$1" "$GROUP" "$HEARTBEAT_MS"
  sed -i "s/name: it-service/name: $2/" "$1"
  mkdir -p "$WORK/state-$2"
  cat >>"$1" <<YAML
  ownership_strength: $3
  takeover_warmup_ms: 2000
  state_dir: state-$2
  output_ownership: $OWNERSHIP
YAML
}
instance_config "$WORK/primary.yaml" primary 20
instance_config "$WORK/standby.yaml" standby 10
step_scenario "$WORK/scenario.yaml" standby-$MODE 60 23 "$GROUP" 3 1.5
# check_isolation_kept LINE WHAT: every health after line LINE says ISOLATED with channel 2
# isolated. Under ThreadSanitizer (FDI_TEST_TIME_SCALE > 1: 4 instrumented processes on 2 cores)
# the standby's samples were starved for ~270 ms right as the primary's lease expired, in two CI
# runs of two, and it rightly said STALE, then DEGRADED while its channels came back one by one,
# still with channel 2 isolated: there (only) such a health that keeps the isolation is tolerated
# and logged. In release the check is strict (and has passed so in every run).
check_isolation_kept() {
  local rows bad stale
  rows=$(health_rows "$1")
  if (( TIME_SCALE > 1 )); then
    stale=$(awk '($3 == "STALE" || $3 == "DEGRADED") && $4 == "[2]"' <<<"$rows")
    [ -z "$stale" ] || log "tolerated under the time scale $TIME_SCALE (samples starved, isolation kept): $stale"
    bad=$(awk '!($3 == "ISOLATED" || $3 == "STALE" || $3 == "DEGRADED") || $4 != "[2]"' <<<"$rows")
  else
    bad=$(awk '$3 != "ISOLATED" || $4 != "[2]"' <<<"$rows")
  fi
  [ -z "$bad" ] || fail "$2: $bad"
  [ -n "$rows" ] || fail "$2: no health at all"
  [ "$(tail -n 1 <<<"$rows" | cut -d' ' -f3)" = ISOLATED ] || fail "$2: the last health is not ISOLATED"
}
ms_now() { echo $(($(date +%s%N) / 1000000)); }
# health_from LINE: the health lines after line LINE, "received_ns from state isolated_channels"
health_rows() {
  tail -n +$(($1 + 1)) "$WORK/monitor.out" | grep '"type":"health","group_id":"gyro"' |
    sed -E 's/.*"state":"([A-Z_]+)".*"received_ns":([0-9]+).*"isolated_channels":\[([0-9,]*)\].*"from":"([^"]*)".*/\2 \4 \1 [\3]/'
}

start primary "$SERVICE" --config "$WORK/primary.yaml" --domain "$DOMAIN"
start standby "$SERVICE" --config "$WORK/standby.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1 --ownership "$OWNERSHIP"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 20
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 2 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"ISOLATED".*"from":"primary"' 20
wait_for "$WORK/standby.err" "isolated sensor 3 \(channel_id 2\)|adopted the isolation of sensor 3" 10
sleep 1

# ---- failover
lines=$(wc -l <"$WORK/monitor.out")
t_fail=$(ms_now)
if [ "$MODE" = kill ]; then stop primary KILL; else kill -STOP "$(pid_of primary)"; fi
first=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro".*"from":"standby"' 10)
sleep 2
last_primary=$(head -n "$lines" "$WORK/monitor.out" | grep '"type":"health","group_id":"gyro".*"from":"primary"' | tail -n 1)
gap_ms=$(( ($(field "$first" received_ns) - $(field "$last_primary" received_ns)) / 1000000 ))
log "failover ($MODE): the standby's first health came $gap_ms ms after the primary's last (health deadline $((2 * HEARTBEAT_MS + 1000)) ms: 2 x heartbeat + the service participant lease)"
(( gap_ms <= 2 * HEARTBEAT_MS + 1000 )) || fail "health gap of $gap_ms ms across the failover (deadline $((2 * HEARTBEAT_MS + 1000)) ms)"
check_isolation_kept "$lines" "health after the failover lost the isolation"
# the gap in fdi/recovered: the largest interval between two estimates around the failover
rec_gap_ms=$(grep '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" | sed -E 's/.*"received_ns":([0-9]+).*/\1/' |
  awk -v lo=$(( (t_fail - 1000) * 1000000 )) -v hi=$(( (t_fail + 2000) * 1000000 )) \
    '$1 >= lo && $1 <= hi { if (p) { d = $1 - p; if (d > m) m = d } p = $1 } END { printf "%d", m / 1000000 }')
log "failover ($MODE): largest gap in fdi/recovered: $rec_gap_ms ms (participant lease 1000 ms; the group runs at 100 Hz)"
(( rec_gap_ms < 1700 )) || fail "fdi/recovered stopped for $rec_gap_ms ms across the failover"
grep -q "this instance owns the group's outputs" "$WORK/standby.err" || fail "the standby never said it owns the group"

# ---- the primary comes back
lines=$(wc -l <"$WORK/monitor.out")
if [ "$MODE" = kill ]; then
  start primary2 "$SERVICE" --config "$WORK/primary.yaml" --domain "$DOMAIN"
  back_log="$WORK/primary2.err"
else
  kill -CONT "$(pid_of primary)"
  back_log="$WORK/primary.err"
fi
wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro".*"from":"primary"' 15 >/dev/null
sleep 2
check_isolation_kept "$lines" "a flap while the primary took over again"
for topic in health recovered; do  # each topic has its own owner: one switch in each
  switches=$(tail -n +$((lines + 1)) "$WORK/monitor.out" | grep "\"type\":\"$topic\"" | grep -o '"from":"[a-z]*"' | uniq | tr '\n' ' ')
  [ "$switches" = '"from":"standby" "from":"primary" ' ] || fail "the $topic writer did not switch back exactly once: $switches"
done
if [ "$MODE" = kill ]; then
  grep -q "restored isolation of sensor 3 (channel_id 2)" "$back_log" || fail "the restarted primary did not restore the isolation"
else
  # stopped longer than its 1 s participant lease: its peers dropped it, so it joins again with a
  # new participant (without that it was, about once in 15 runs, never sent samples again)
  grep -q "joining again with a new participant" "$back_log" || fail "the resumed primary did not join the domain again"
fi
grep -q "outputs on" "$back_log" || fail "no 'outputs on' line from the primary"

stop sim
stop monitor
stop standby
[ "$MODE" = kill ] && stop primary2 || stop primary
clean_domain_shm
log "PASS: hot standby ($MODE, $OWNERSHIP outputs): health gap $gap_ms ms, recovered gap $rec_gap_ms ms, isolation kept, one switch back"
