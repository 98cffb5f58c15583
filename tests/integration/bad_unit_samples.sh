#!/usr/bin/env bash
# GIVEN a healthy group of four 3-axis units published as fdi/unit_sample (one message per unit
# per epoch), with a NaN, a +Inf and a value beyond saturation inside unit samples, a unit id
# the group does not have, and a duplicate sent per channel on fdi/sample to the same group,
# THEN each is counted under its reason on its own channel (the unknown unit as
# unknown_channel), the service neither crashes nor stops, nothing is detected, and every
# recovered estimate is finite and within 1e-3 deg/s of the truth. With the default group filter,
# of fdi-garbler's payloads the 2 truncated ones (group id "gyro" readable) are counted as
# undecodable, and the 2 whose group id cannot be read never reach it (filtered, like another
# group's samples).
# usage: bad_unit_samples.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
# four FOG triads turned apart, detection only (no strategy)
cat >"$WORK/units.yaml" <<YAML
group:
  name: four_triads
  sample_rate_hz: 100
  units:
    - {name: a, model: $CONFIGS/sensors/main_eg1300.yaml, rotation_deg: [0, 0, 0]}
    - {name: b, model: $CONFIGS/sensors/main_eg1300.yaml, rotation_deg: [10, 20, 30]}
    - {name: c, model: $CONFIGS/sensors/main_eg1300.yaml, rotation_deg: [40, -25, 65]}
    - {name: d, model: $CONFIGS/sensors/main_eg1300.yaml, rotation_deg: [-35, 50, -80]}
  filters: {median_window: 3, median_z_limit: 1.0, wma_half_width: 2}
  detection: {tau_deg_s: 1.0e-3}
YAML
service_config "$WORK/service.yaml" "$WORK/units.yaml" 300
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: bad-unit-samples
  duration_s: 4
  real_time: true
  start_delay_s: 0
  seed: 8
  trajectory: {constant_deg_s: [1.0, 2.0, 3.0]}
  groups:
    - id: gyro
      config: $WORK/units.yaml
      wire: unit
      bad_samples:
        - {kind: nan, epoch: 100, channel: 5}            # unit b, y
        - {kind: pos_inf, epoch: 120, channel: 9}        # unit c, z
        - {kind: beyond_range, epoch: 140, channel: 12}  # unit d, z
        - {kind: unknown_unit, epoch: 160}
        - {kind: duplicate_epoch, epoch: 180, channel: 1}
YAML
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
for kind in truncated encapsulation; do
  "$BUILD/bin/fdi-garbler" --domain "$DOMAIN" --kind $kind --count 2 >>"$WORK/garbler.out" 2>&1 || { cat "$WORK/garbler.out"; fail "fdi-garbler --kind $kind failed"; }
done
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
grep -q "readers of fdi/unit_sample matched: 1" "$WORK/sim.err" || fail "the service's unit sample reader did not match"
sleep 1
kill -0 "$(pid_of service)" 2>/dev/null || fail "the service died"
h=$(grep '"type":"health","group_id":"gyro"' "$WORK/monitor.out" | grep '"last_epoch":399' | tail -n 1)
[ -n "$h" ] || h=$(last_health gyro)
expect() { local got; got=$(sed -n "s/.*\"rejected\":{[^}]*\"$1\":\([0-9]*\).*/\1/p" <<<"$h"); [ "$got" = "$2" ] || fail "rejected.$1 = $got, expected $2: $h"; }
expect nan 1
expect inf 1
expect out_of_range 1
expect unknown_channel 1
expect duplicate 1
expect out_of_order 0
expect undecodable 2
# per channel: the NaN on channel_id 4, the Inf on 8, the beyond-range value on 11, the duplicate on 0
for c in 0 4 8 11; do
  grep -q "{\"channel_id\":$c,\"state\":\"[A-Z]*\",\"reason_mask\":[0-9]*,\"rejected_samples\":1," <<<"$h" || fail "channel_id $c: not 1 rejected sample: $h"
done
n_rejected=$(grep -o '"rejected_samples":[0-9]*,' <<<"$h" | grep -vc '"rejected_samples":0,' || true)
[ "$n_rejected" = 4 ] || fail "$n_rejected channels with rejected samples, expected 4: $h"
[ "$(field "$h" isolated_channel)" = -1 ] || fail "a channel was isolated: $h"
grep -q 'FAULT_DETECTED' "$WORK/service.err" && fail "a bad sample raised a detection"
grep -q "channel_id 4 OK -> SUSPECT (reasons 0x8)" "$WORK/service.err" || fail "channel_id 4 did not go SUSPECT with the NaN reason bit"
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
log "PASS: bad unit samples counted per channel, the unknown unit as unknown_channel; $n estimates, all finite and within 1e-3 deg/s"
