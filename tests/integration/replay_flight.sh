#!/usr/bin/env bash
# GIVEN a real quadrotor flight (data/quadrotor-mimu/horizontal/path_12: four Xsens DOT units,
# 120 Hz, 18.5 s) replayed in real time by fdi-sim as fdi/unit_sample, twice at once: group
# "imu" with a 10 deg/s step on unit imu2's y axis from t = 12 s, group "clean" untouched; the
# service running configs/groups/quadrotor_mimu.yaml (imu_array) for both.
# THEN "imu" calibrates, then is ISOLATED on imu2's y channel (channel_id 4) after the onset,
# with calibration messages (calibrating, tracking) on fdi/calibration and the estimates in the
# service's log; "clean" stays NOMINAL to the end of the flight with no isolation.
# usage: replay_flight.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/quadrotor_mimu.yaml"
FORMAT="$CONFIGS/recordings/quadrotor_mimu_paths.yaml"
FLIGHT=$(cd "$CONFIGS/../data/quadrotor-mimu/horizontal/path_12" && pwd) || fail "no flight data beside $CONFIGS"
cat >"$WORK/service.yaml" <<YAML
service:
  name: it-service
  log_level: info
  heartbeat_ms: 500
  deadline_ms: 200
  liveliness_lease_ms: 1000
  groups:
    - {id: imu, quantity: angular_rate, config: $GROUP}
    - {id: clean, quantity: angular_rate, config: $GROUP}
YAML
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: flight
  duration_s: 60
  real_time: true
  start_delay_s: 0
  groups:
    - id: imu
      config: $GROUP
      recording: {format: $FORMAT, path: $FLIGHT}
      faults: [{type: step, unit: imu2, axis: y, onset_s: 12, magnitude_deg_s: 10}]
    - id: clean
      config: $GROUP
      recording: {format: $FORMAT, path: $FLIGHT}
YAML
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"clean"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1
wait_exit sim 40
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
grep -q "recording path_12 .* 2221 epochs at 120 Hz" "$WORK/sim.err" || fail "fdi-sim did not log the recording it loaded"
grep -q "imu2: 2221 rows" "$WORK/sim.err" || fail "fdi-sim did not log the loader's report"
grep -q "published 2221 epochs x 24 channel(s)" "$WORK/sim.err" || fail "the replay did not publish the flight's 2221 epochs"
sleep 1  # the last epochs' health

# the faulty group: calibrated first, isolated on imu2 y after the onset (epoch 12 s x 120 Hz = 1440)
iso=$(wait_for_after "$WORK/monitor.out" 0 '"type":"health","group_id":"imu","state":"ISOLATED"' 5)
[ "$(field "$iso" isolated_channel)" = 4 ] || fail "isolated channel $(field "$iso" isolated_channel), expected 4 (imu2 y): $iso"
det=$(field "$iso" detection_epoch)
(( det >= 1440 )) || fail "detected at epoch $det, before the fault's onset at epoch 1440"
grep -q 'group imu: isolated sensor 5 (channel_id 4, unit imu2 y) by imu_array' "$WORK/service.err" ||
  fail "the service did not log the isolation of imu2 y"
# calibration: messages on fdi/calibration, calibrating then tracking, with estimates
cal=$(grep '"type":"calibration","group_id":"imu"' "$WORK/monitor.out" || true)
[ -n "$cal" ] || fail "no calibration message for group imu"
grep -q '"state":"calibrating"' <<<"$cal" || fail "no calibrating message"
track=$(grep -m1 '"state":"tracking"' <<<"$cal") || fail "no tracking message: calibration never completed"
grep -q '"name":"bias_deg_s","unit_id":1,"channel_id":4' <<<"$track" || fail "no bias estimate of channel 4 in: $track"
grep -q 'group imu: calibration calibrating -> tracking' "$WORK/service.err" || fail "no calibration log line"
grep -q 'group imu: calibrated unit imu2 (unit_id 1): .*y (channel_id 4): bias_deg_s [-0-9.e]* ± ' "$WORK/service.err" ||
  fail "the calibration's estimates (value ± sigma) of imu2 are not in the log"

# the clean group: NOMINAL to the end of the flight, never detected, never isolated
clean=$(grep '"type":"health","group_id":"clean"' "$WORK/monitor.out")
bad=$(grep -E '"state":"(FAULT_DETECTED|ISOLATED)"|"isolated_channel":[0-9]' <<<"$clean" || true)
[ -z "$bad" ] || fail "the fault-free flight was not NOMINAL throughout: ${bad%%$'\n'*}"
grep -q 'group clean: .*FAULT_DETECTED\|group clean: isolated' "$WORK/service.err" && fail "the service logged a detection on the fault-free flight"
end=$(grep '"state":"NOMINAL"' <<<"$clean" | tail -n 1)
(( $(field "$end" last_epoch) >= 2150 )) || fail "the fault-free group's last NOMINAL health is at epoch $(field "$end" last_epoch), before the end"
grep -q '"type":"calibration","group_id":"clean","state":"tracking"' "$WORK/monitor.out" || fail "the fault-free group never calibrated"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
[ -z "$(new_shm_files)" ] || fail "shared-memory files left: $(new_shm_files)"
log "PASS: real flight replayed as unit samples; imu2 y isolated (detected at epoch $det, onset 1440); calibration tracked; fault-free flight NOMINAL to epoch $(field "$end" last_epoch)"
