#!/usr/bin/env bash
# ROS 2's /diagnostics and the recovered IMU, read as a ROS 2 node reads them, by another DDS
# implementation. GIVEN the service with `ros2: {diagnostics: true, imu: true, frame_id:
# imu_link}` and a heartbeat of 3 s, and a Cyclone DDS program with the readers ROS 2's
# middleware makes (types from idlc on ros2/idl/ros2_msgs.idl, SHARED ownership): rt/diagnostics
# (diagnostic_msgs::msg::dds_::DiagnosticArray_, ROS 2's default QoS: RELIABLE, VOLATILE,
# KEEP_LAST 10) and rt/fdi/gyro/imu (sensor_msgs::msg::dds_::Imu_, sensor-data QoS:
# BEST_EFFORT, KEEP_LAST 5), WHEN the simulator steps gyro sensor 3 by 0.1 deg/s at 4 s, THEN
#  - the status `fdi/gyro` (hardware_id gyro) is OK with message NOMINAL before the step, then
#    ERROR with message `ISOLATED: sensor 3` and the key-values statistic, threshold, strategy,
#    isolated_channels and owner; and comes at least at 1 Hz (no gap over 1.3 s, though
#    health's heartbeat is 3 s);
#  - the IMU messages come at the group's rate (100 Hz: >= 80 per s), frame imu_link, stamped
#    with the sample's time (within 1 s of reception), no orientation and no acceleration
#    (covariance[0] = -1), an angular velocity in rad/s under 1 rad/s, and a positive diagonal
#    covariance below (0.01 rad/s)^2 once it is known, before and after the isolation;
#  - with `ros2: {health: true}`, rt/fdi/gyro/health (fdi_msgs::msg::dds_::Health_, keyless,
#    RELIABLE, TRANSIENT_LOCAL, KEEP_LAST 1) says ISOLATED with isolated_channel_names
#    `sensor 3`, owner it-service; and late joiners after the isolation, one TRANSIENT_LOCAL and
#    one with ROS 2's default profile (VOLATILE: the service republishes when a reader joins),
#    each get the current health (sensor 3 still isolated) within 200 ms of matching.
# usage: diagnostics.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
source "$(dirname "$0")/../interop/cyclone_lib.sh"
cyclone_build_idl ros2_reader "$(dirname "$0")/cyclone_ros2_reader.c" "$REPO/ros2/idl/ros2_msgs.idl"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 3000
printf '  ros2: {diagnostics: true, imu: true, health: true, frame_id: imu_link}\n' >>"$WORK/service.yaml"
step_scenario "$WORK/scenario.yaml" ros2-diagnostics 6 5 "$GROUP" 3 4.0
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start diag "$WORK/cyclone/ros2_reader" "$DOMAIN" 20 gyro
wait_for "$WORK/diag.out" 'name=fdi/gyro' 15   # the service's STALE status before any sample: matched
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
err=$(wait_for_after "$WORK/diag.out" 0 'level=2 name=fdi/gyro hardware_id=gyro message=ISOLATED: sensor 3 \|' 5)
# late joiners of rt/fdi/gyro/health, as a ROS 2 node subscribing now: TRANSIENT_LOCAL, and
# ROS 2's default profile (VOLATILE)
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start late_tl "$WORK/cyclone/ros2_reader" "$DOMAIN" 2 gyro sensor_data transient_local
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start late_vol "$WORK/cyclone/ros2_reader" "$DOMAIN" 2 gyro sensor_data volatile
wait_exit late_tl 15
wait_exit late_vol 10
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
stop diag TERM  # a background job ignores SIGINT
grep -Eq '^health .* group=gyro .*state=2 quantity=0 owner=it-service strategy=aux_sensor channels=[0-9]+ isolated=sensor 3$' "$WORK/diag.out" ||
  fail "no ISOLATED health naming sensor 3 on rt/fdi/gyro/health: $(grep '^health ' "$WORK/diag.out" | tail -n 2)"
late_report=""
for late in late_tl late_vol; do
  first=$(awk '/^health_matched / { split($2, a, "="); m = a[2] } /^health / && m && !h { split($2, a, "="); h = a[2]; line = $0 }
    END { if (m && h) printf "%d %s\n", (h - m) / 1e6, line }' "$WORK/$late.out")
  [ -n "$first" ] || fail "$late: no health after matching rt/fdi/gyro/health: $(head -c 600 "$WORK/$late.out")"
  ms=${first%% *}
  (( ms <= 200 )) || fail "$late: the first health came $ms ms after matching (200 ms at most): ${first#* }"
  [[ "$first" == *" isolated=sensor 3" ]] || fail "$late: its first health does not name sensor 3 isolated: ${first#* }"
  late_report+=" $late ${ms} ms;"
done
grep -q 'level=0 name=fdi/gyro hardware_id=gyro message=NOMINAL |' "$WORK/diag.out" || fail "no OK/NOMINAL status before the step"
for kv in 'state=ISOLATED' 'statistic=[-0-9.e+]+' 'threshold=[0-9.e+-]+' 'strategy=aux_sensor' 'isolated_channels=sensor 3' 'owner=it-service'; do
  grep -Eq "[ ;]$kv(;|\$)" <<<"$err" || fail "the ERROR status lacks $kv: $err"
done
# the order of levels: STALE (before samples), OK, then WARN and ERROR, and STALE once the
# simulator has ended (the isolation kept: its message still names sensor 3)
levels=$(grep -o 'level=[0-9] name=fdi/gyro' "$WORK/diag.out" | cut -c7 | uniq | tr -d '\n')
[[ "$levels" =~ ^3+0+1?2+3*$ ]] || fail "levels in order of arrival $levels (expected STALE, OK, [WARN], ERROR, [STALE])"
# at least 1 Hz from the first OK status on (health's heartbeat is 3 s)
gap=$(awk '/level=0 name=fdi\/gyro/ {on=1} on && /name=fdi\/gyro/ {split($2, a, "="); t = a[2]; if (p) {g = (t - p) / 1e6; if (g > m) m = g}; p = t} END {printf "%d", m}' "$WORK/diag.out")
(( gap <= 1300 )) || fail "a gap of $gap ms between two statuses (1 Hz expected)"
n=$(grep -c 'name=fdi/gyro' "$WORK/diag.out")
# the recovered IMU
grep '^imu ' "$WORK/diag.out" >"$WORK/imu.lines" || fail "no message on rt/fdi/gyro/imu"
imu_report=$(awk -v err_t="$(cut -d' ' -f2 <<<"$err" | cut -d= -f2)" '
  { split($2, a, "="); t = a[2]; split($3, b, "="); st = b[2]; split($4, f, "="); split($5, w, "[=,]"); split($6, c, "[=,]");
    split($7, o, "="); split($9, q, "[=,]")
    if (f[2] != "imu_link") { print "FAIL frame " f[2]; exit }
    if (o[2] != -1 || q[2] != -1) { print "FAIL orientation/acceleration covariance[0] " o[2] " " q[2]; exit }
    lag = (t - st) / 1e9; if (lag < -1 || lag > 1) { print "FAIL stamp " lag " s from reception"; exit }
    for (i = 2; i <= 4; i++) if (w[i] > 1 || w[i] < -1) { print "FAIL angular velocity " $5; exit }
    if (c[2] != -1) {
      known++; if (t < err_t) before++; else after++
      for (i = 2; i <= 10; i += 4) if (!(c[i] > 0 && c[i] < 1e-4)) { print "FAIL covariance diagonal " $6; exit }
    }
    if (!t0) t0 = t; t1 = t; n++ }
  END { if (n < 2) { print "FAIL only " n " IMU messages"; exit }
        rate = (n - 1) / ((t1 - t0) / 1e9); if (rate < 80) { printf "FAIL %.0f IMU messages per s\n", rate; exit }
        if (before < 50 || after < 50) { print "FAIL covariance known in " before " messages before the ERROR and " after " after"; exit }
        printf "%d IMU messages (%.0f per s), covariance known in %d before and %d after the isolation\n", n, rate, before, after }' "$WORK/imu.lines")
[[ "$imu_report" != FAIL* ]] || fail "rt/fdi/gyro/imu: $imu_report"
log "PASS: $n statuses of fdi/gyro on rt/diagnostics (largest gap $gap ms), levels $levels; ERROR: ${err#*message=}; $imu_report; rt/fdi/gyro/health ISOLATED sensor 3, late joiners' first health after matching:$late_report"
