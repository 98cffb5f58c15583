#!/usr/bin/env bash
# ROS 2's /diagnostics, read as a ROS 2 node reads it, by another DDS implementation.
# GIVEN the service with `ros2: {diagnostics: true}` and a heartbeat of 3 s, and a Cyclone DDS
# reader of rt/diagnostics made as ROS 2's middleware makes it (type
# diagnostic_msgs::msg::dds_::DiagnosticArray_ from idlc on ros2/idl/ros2_msgs.idl, ROS 2's
# default QoS: RELIABLE, VOLATILE, KEEP_LAST 10, SHARED), WHEN the simulator steps gyro sensor 3
# by 0.1 deg/s at 4 s, THEN the reader gets status `fdi/gyro` (hardware_id gyro): OK with message
# NOMINAL before the step, then ERROR with message `ISOLATED: sensor 3` and the key-values
# statistic, threshold, strategy, isolated_channels and owner; and at least at 1 Hz (no gap over
# 1.3 s between two statuses, though health's heartbeat is 3 s).
# usage: diagnostics.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
source "$(dirname "$0")/../interop/cyclone_lib.sh"
cyclone_build_idl diagnostics "$(dirname "$0")/cyclone_diagnostics.c" "$REPO/ros2/idl/ros2_msgs.idl"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP" 3000
printf '  ros2: {diagnostics: true}\n' >>"$WORK/service.yaml"
step_scenario "$WORK/scenario.yaml" ros2-diagnostics 6 5 "$GROUP" 3 4.0
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start diag "$WORK/cyclone/diagnostics" "$DOMAIN" 20
wait_for "$WORK/diag.out" 'name=fdi/gyro' 15   # the service's STALE status before any sample: matched
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
err=$(wait_for_after "$WORK/diag.out" 0 'level=2 name=fdi/gyro hardware_id=gyro message=ISOLATED: sensor 3 \|' 5)
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
stop diag TERM  # a background job ignores SIGINT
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
log "PASS: $n statuses of fdi/gyro on rt/diagnostics (largest gap $gap ms), levels $levels; ERROR: ${err#*message=}"
