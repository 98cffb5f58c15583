#!/usr/bin/env bash
# GIVEN a recorded 3-axis log (CSV: time, x, y, z in rad/s), replayed into the aux_sensor
# group's geometry as in sec. 4.8 (m4 = H m3, noise raised by 2/sqrt(3)) with a 0.1 deg/s step
# injected in sensor 1 at 2 s, THEN the service isolates sensor 1 and the recovered estimate is
# the log's rate in deg/s.
# usage: replay_log.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
# 5 s at 100 Hz of a slow rotation about a tilted axis, in rad/s
awk 'BEGIN { print "time_s,wx_rad_s,wy_rad_s,wz_rad_s";
  for (k = 0; k < 500; ++k) { t = k / 100; printf "%.2f,%.9f,%.9f,%.9f\n", t, 0.01, -0.02 + 0.001 * t, 0.03 } }' >"$WORK/log.csv"
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: replay
  duration_s: 60
  real_time: true
  start_delay_s: 0
  seed: 9
  groups:
    - id: gyro
      config: $GROUP
      replay: {file: log.csv, columns: [1, 2, 3], scale: 57.29577951308232, log_noise_sigma: 2.8e-6}
      faults: [{type: step, channel: 1, onset_s: 2.0, magnitude_deg_s: 0.1}]
YAML
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
grep -q "500 epochs" "$WORK/sim.err" || fail "the replay did not last the log's 500 rows"
iso=$(wait_for_after "$WORK/monitor.out" 0 '"group_id":"gyro","state":"ISOLATED"' 5)
[ "$(field "$iso" isolated_channel)" = 0 ] || fail "isolated channel $(field "$iso" isolated_channel), expected 0"
# the last estimate against the log: (0.01, -0.02 + 0.001 t, 0.03) rad/s at t = epoch / 100
last=$(grep '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" | tail -n 1)
ep=$(field "$last" epoch)
est=$(sed -n 's/.*"estimate":\[\([^]]*\)\].*/\1/p' <<<"$last")
awk -F, -v e="$est" -v ep="$ep" 'BEGIN { split(e, v, ","); r = 57.29577951308232; t = ep / 100;
  d = (v[1] - 0.01 * r) ^ 2 + (v[2] - (-0.02 + 0.001 * t) * r) ^ 2 + (v[3] - 0.03 * r) ^ 2;
  exit !(d < 1e-6) }' || fail "estimate [$est] at epoch $ep is not the log's rate"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: replayed log, sensor 1 isolated, estimate [$est] deg/s at epoch $ep"
