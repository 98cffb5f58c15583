#!/usr/bin/env bash
# ROS 2 in, from another DDS implementation. GIVEN four IMU drivers written in C on Cyclone DDS
# 0.10 as ROS 2's middleware makes publishers (tests/ros2/cyclone_imu_driver.c: rt/imu1/data ..
# rt/imu4/data, sensor_msgs::msg::dds_::Imu_ from idlc on ros2/idl/ros2_msgs.idl, no key, ROS 2's
# default QoS: RELIABLE), each on its own clock (100, 250, 400 and 1000 Hz, their own phases,
# header.stamp the sample's instant), all measuring the same known body rate plus their own noise
# and bias, imu2's y axis stepping by 10 deg/s at 9 s; the service on the shipped
# configs/ros2/quadrotor_mimu.yaml (its sensor-data readers); a Cyclone DDS reader of
# /diagnostics and of /fdi/quadrotor_mimu/imu with ROS 2's default QoS (RELIABLE). THEN
#  - an ERROR status `ISOLATED: imu2 y` within 1.5 s of the step, no WARN or ERROR before it;
#  - the recovered rate follows the true body rate (within 0.5 deg/s in the median 0.25 s window
#    on every axis, before the step and after the isolation; keeping imu2 would put y 2.5 off);
#  - no sample rejected: a driver that stamps each sample at its instant makes no bad ones.
# usage: ros2_cyclone_drivers.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
source "$(dirname "$0")/../interop/cyclone_lib.sh"
source "$(dirname "$0")/ros2_lib.sh"
IDL="$REPO/ros2/idl/ros2_msgs.idl"
cyclone_build_idl ros2_reader "$(dirname "$0")/cyclone_ros2_reader.c" "$IDL"
cyclone_build_idl imu_driver "$(dirname "$0")/cyclone_imu_driver.c" "$IDL"
STEP_S=9
sed "s|config: ../groups/|config: $CONFIGS/groups/|" "$CONFIGS/ros2/quadrotor_mimu.yaml" >"$WORK/service.yaml"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start diag "$WORK/cyclone/ros2_reader" "$DOMAIN" 40 quadrotor_mimu default
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/diag.out" 'name=fdi/quadrotor_mimu' 15
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start drivers "$WORK/cyclone/imu_driver" "$DOMAIN" 12.5 default 1 1 10 "$STEP_S"
wait_exit drivers 40
[ "$STOP_STATUS" = 0 ] || fail "the Cyclone drivers exited with $STOP_STATUS"
summary=$(grep 'cyclone-imu-driver: published' "$WORK/drivers.out") || fail "the drivers printed no summary"
t0=$(sed 's/.*t0_ns=\([0-9]*\).*/\1/' <<<"$summary")
onset_ns=$((t0 + STEP_S * 1000000000))
sleep 1
stop diag TERM
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
error_after "$onset_ns"
# the recovered rate against the true one, w(t) at the message's stamp (the drivers' formula)
grep '^imu ' "$WORK/diag.out" >"$WORK/imu.lines" || fail "no message on rt/fdi/quadrotor_mimu/imu (read RELIABLE)"
track() {  # track FROM_S TO_S: windows and the median window's |error| per axis
  awk -v t0="$t0" -v lo="$1" -v hi="$2" '
    { split($3, s, "="); t = (s[2] - t0) / 1e9; if (t < lo || t >= hi) next
      split($5, w, "[=,]"); k = int(t * 4)
      e[k, 0] = e[k, 0] " " (w[2] * 57.29577951308232 - 20 * sin(0.9 * t))
      e[k, 1] = e[k, 1] " " (w[3] * 57.29577951308232 - 15 * sin(1.3 * t + 1))
      e[k, 2] = e[k, 2] " " (w[4] * 57.29577951308232 - 10 * sin(0.7 * t + 2)); n[k]++ }
    function med(str,   a, m, i, j, x) { m = split(str, a, " "); for (i = 2; i <= m; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] + 0 > x + 0; j--) a[j + 1] = a[j]; a[j + 1] = x }
      return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2 }
    END { c = 0; for (k in n) if (n[k] >= 10) { c++; for (ax = 0; ax < 3; ax++) { v = med(e[k, ax]); if (v < 0) v = -v; m[ax] = m[ax] " " v } }
          printf "windows=%d median_x=%.2f median_y=%.2f median_z=%.2f\n", c, med(m[0]), med(m[1]), med(m[2]) }' "$WORK/imu.lines"
}
before=$(track 6.5 "$STEP_S")
after=$(track "$(awk -v e="$t_err" -v t="$t0" 'BEGIN { print (e - t) / 1e9 + 0.25 }')" 12.5)
for r in "$before" "$after"; do
  (( $(sed 's/windows=\([0-9]*\).*/\1/' <<<"$r") >= 8 )) || fail "too few 0.25 s windows of the recovered rate: $r"
  for a in x y z; do
    awk -v m="$(sed "s/.*median_$a=\([0-9.]*\).*/\1/" <<<"$r")" 'BEGIN { exit !(m <= 0.5) }' ||
      fail "the recovered $a rate is off the true body rate: before the step $before, after the isolation $after"
  done
done
last=$(grep '"type":"health","group_id":"quadrotor_mimu"' "$WORK/monitor.out" | tail -n 1)
for k in nan inf out_of_range duplicate out_of_order unknown_channel conflicting; do
  [ "$(field "$last" "$k")" = 0 ] || fail "rejected $k = $(field "$last" "$k"): $last"
done
log "PASS: Cyclone DDS drivers ($summary): ERROR 'ISOLATED: imu2 y' $delay_ms ms after the step, none before; recovered vs the true rate before the step $before, after the isolation $after (deg/s); nothing rejected"
