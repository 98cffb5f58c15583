#!/usr/bin/env bash
# GIVEN a healthy constant-rate scenario with every kind of bad sample on the wire (NaN, +Inf,
# -Inf, beyond saturation, a duplicate epoch, an out-of-order epoch, an unknown channel id,
# a group the service does not run), and payloads that are not a Sample's CDR at all (fdi-garbler:
# a truncated one and one with a bad encapsulation; 2 each), THEN each is counted under its
# reason in health (the payloads as undecodable, 4: once each), the
# service neither crashes nor stops, no main is isolated, and every recovered estimate is
# finite and within 1e-3 deg/s of the truth.
# usage: bad_samples.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 300
# the diagnosis mode: every group's samples reach the service, so that the one for a group it
# does not run is counted as unknown_group (with the default content filter it never arrives:
# tests/fleet)
echo "  group_filter: false" >>"$WORK/service.yaml"
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: bad-samples
  duration_s: 4
  real_time: true
  start_delay_s: 0
  seed: 8
  trajectory: {constant_deg_s: [1.0, 2.0, 3.0]}
  groups:
    - id: gyro
      config: $GROUP
      bad_samples:
        - {kind: nan, epoch: 100, channel: 1}
        - {kind: pos_inf, epoch: 120, channel: 2}
        - {kind: neg_inf, epoch: 140, channel: 3}
        - {kind: beyond_range, epoch: 160, channel: 4}
        - {kind: duplicate_epoch, epoch: 180, channel: 1}
        - {kind: old_epoch, epoch: 200, channel: 2}
        - {kind: unknown_channel, epoch: 220, channel: 1}
        - {kind: wrong_group, epoch: 240, channel: 1}
        - {kind: nan, epoch: 260, channel: 5}
YAML
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
for kind in truncated encapsulation; do
  "$BUILD/bin/fdi-garbler" --domain "$DOMAIN" --kind $kind --count 2 >>"$WORK/garbler.out" 2>&1 || { cat "$WORK/garbler.out"; fail "fdi-garbler --kind $kind failed"; }
done
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
sleep 1
kill -0 "$(pid_of service)" 2>/dev/null || fail "the service died"
h=$(grep '"type":"health","group_id":"gyro"' "$WORK/monitor.out" | grep '"last_epoch":399' | tail -n 1)
[ -n "$h" ] || h=$(last_health gyro)
expect() { local got; got=$(sed -n "s/.*\"rejected\":{[^}]*\"$1\":\([0-9]*\).*/\1/p" <<<"$h"); [ "$got" = "$2" ] || fail "rejected.$1 = $got, expected $2: $h"; }
expect nan 2
expect inf 2
expect out_of_range 1
expect duplicate 1
expect out_of_order 1
expect unknown_channel 1
expect unknown_group 1
expect undecodable 4
grep -q "sample(s) whose payload did not decode" "$WORK/service.err" || fail "the undecodable payloads were not logged"
[ "$(field "$h" isolated_channel)" = -1 ] || fail "a channel was isolated: $h"
grep -q 'FAULT_DETECTED' "$WORK/service.err" && fail "a bad sample raised a detection"
grep -q "OK -> SUSPECT (reasons 0x8)" "$WORK/service.err" || fail "no channel went SUSPECT with the NaN reason bit"
n=$(grep -c '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out")
(( n >= 390 )) || fail "only $n recovered estimates for 400 epochs"
bad=$(grep '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" |
  sed -n 's/.*"estimate":\[\([^]]*\)\].*/\1/p' |
  awk -F, '{ if ($1 == "null" || $2 == "null" || $3 == "null") { print; next }
             d = ($1 - 1) ^ 2 + ($2 - 2) ^ 2 + ($3 - 3) ^ 2; if (d > 1e-6 && ++n <= 3) print }')
[ -z "$bad" ] || fail "corrupted estimates: $bad"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: every bad sample counted; $n estimates, all finite and within 1e-3 deg/s"
