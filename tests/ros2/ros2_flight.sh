#!/usr/bin/env bash
# A live robot as ROS 2 has it, end to end. GIVEN a real flight (data/quadrotor-mimu/horizontal/
# path_12, four Xsens DOT units, 18.5 s) with a 10 deg/s step on unit imu2's y axis from 12 s,
# published by fdi-sim as four ROS 2 IMU drivers each on its own clock (--ros2-imu /imu{unit}/data
# --unit-clocks: sensor_msgs/msg/Imu on rt/imu1/data .., sensor-data QoS, header.stamp the
# sample's time; each unit its own rate 100 Hz-2 kHz, phase, drift, stamp jitter, FIFO bursts,
# drops, late and bad samples) into the shipped configs/ros2/quadrotor_mimu.yaml, and the same
# flight without the fault by a second fdi-sim on /clean/imu{unit}/data (other clocks) into a
# second group `clean` of the same service; Cyclone DDS programs read /diagnostics and
# /fdi/<group>/imu as ROS 2 nodes do. THEN
#  - an ERROR status `ISOLATED: imu2 y` arrives within 1.5 s of the step's onset;
#  - no WARN or ERROR status of either group before the onset, none of `clean` at all, none of
#    the accelerometer group quadrotor_mimu_accel (read from the same messages) at all;
#  - rt/fdi/quadrotor_mimu/health (fdi_msgs) says ISOLATED naming imu2 y, and
#    .../calibration reports TRACKING with its estimates before the onset;
#  - /fdi/quadrotor_mimu/imu carries the accelerometer group's estimate as its linear_acceleration
#    (paired_accelerometers) in 90 % of its messages after the accelerometers' calibration, with
#    a known covariance, the median magnitude that of gravity in this flight (9.81 +- 1.5 m/s^2; 10.6 measured);
#  - after the isolation the recovered rate is the fault-free flight's: the median 0.25 s window
#    of their paired differences within 1 deg/s on every axis (keeping imu2 would shift y by
#    2.5 deg/s), with the share of windows within 1 deg/s and the baseline before the onset logged;
#  - the bad samples the drivers' clocks make (stamps that cross, repeat, or lie ahead) are
#    counted in the health, and nothing the clocks cannot make.
# usage: ros2_flight.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
source "$(dirname "$0")/../interop/cyclone_lib.sh"
source "$(dirname "$0")/ros2_lib.sh"
cyclone_build_idl ros2_reader "$(dirname "$0")/cyclone_ros2_reader.c" "$REPO/ros2/idl/ros2_msgs.idl"
FLIGHT=$(cd "$CONFIGS/../data/quadrotor-mimu/horizontal/path_12" && pwd) || fail "no flight data beside $CONFIGS"
ONSET_S=12
scenario() {  # scenario FILE GROUP [FAULTS]
  cat >"$1" <<YAML
scenario:
  name: ros2-flight-$2
  seed: $([ "$2" = clean ] && echo 7 || echo 1)
  duration_s: 16   # of the flight's 18.5 s: 3.3 s after the isolation are enough
  real_time: true
  start_delay_s: 0
  groups:
    - id: $2
      config: $CONFIGS/groups/quadrotor_mimu.yaml
      recording: {format: $CONFIGS/recordings/quadrotor_mimu_paths.yaml, path: $FLIGHT}
YAML
  [ -z "${3:-}" ] || echo "      faults: [$3]" >>"$1"
  [ "$2" = clean ] || cat >>"$1" <<YAML
    - id: $2_accel   # the same units' accelerometers: the same messages' linear_acceleration
      quantity: specific_force
      config: $CONFIGS/groups/quadrotor_mimu_accel.yaml
      recording: {format: $CONFIGS/recordings/quadrotor_mimu_paths.yaml, path: $FLIGHT}
YAML
}
scenario "$WORK/faulty.yaml" quadrotor_mimu "{type: step, unit: imu2, axis: y, onset_s: $ONSET_S, magnitude_deg_s: 10}"
scenario "$WORK/clean.yaml" clean
# the shipped config, and the fault-free flight as a second group on its own topics
sed "s|config: ../groups/|config: $CONFIGS/groups/|" "$CONFIGS/ros2/quadrotor_mimu.yaml" >"$WORK/service.yaml"
python3 - "$WORK/service.yaml" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
anchor = "  ros2:\n"
entry = ("    - id: clean\n      quantity: angular_rate\n      config: " +
         s.split("config: ", 1)[1].split("\n", 1)[0] + "\n"
         "      ros2_imu: {qos: sensor_data, topics: {imu1: /clean/imu1/data, imu2: /clean/imu2/data, "
         "imu3: /clean/imu3/data, imu4: /clean/imu4/data}}\n"
         "      retiming: {max_gap_ms: 50, future_tolerance_ms: 1000}\n")
assert anchor in s
s = s.replace(anchor, entry + anchor, 1)
open(p, "w").write(s)
PY
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start diag "$WORK/cyclone/ros2_reader" "$DOMAIN" 45 quadrotor_mimu
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start diag_clean "$WORK/cyclone/ros2_reader" "$DOMAIN" 45 clean
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/diag.out" 'name=fdi/quadrotor_mimu' 15   # the service's STALE status: matched
wait_for "$WORK/diag_clean.out" 'name=fdi/clean' 15
start sim "$SIM" --scenario "$WORK/faulty.yaml" --domain "$DOMAIN" --ros2-imu '/imu{unit}/data' --unit-clocks --wait-readers 1 --quiet
start sim_clean "$SIM" --scenario "$WORK/clean.yaml" --domain "$DOMAIN" --ros2-imu '/clean/imu{unit}/data' --unit-clocks --wait-readers 1 --quiet
wait_exit sim 45
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
wait_exit sim_clean 10
[ "$STOP_STATUS" = 0 ] || fail "the second fdi-sim exited with $STOP_STATUS"
grep -h 'unit imu[0-9] on rt/' "$WORK/sim.err" "$WORK/sim_clean.err" | sed 's/.*\] //' | while read -r l; do log "driver: $l"; done
t0_of() { sed -n 's/.*epoch 0 is stamped \([0-9]*\) ns.*/\1/p' "$1"; }
t0=$(t0_of "$WORK/sim.err")
t0_clean=$(t0_of "$WORK/sim_clean.err")
[ -n "$t0" ] && [ -n "$t0_clean" ] || fail "fdi-sim did not log its stamps' origin"
onset_ns=$((t0 + ONSET_S * 1000000000))
sleep 1
stop diag TERM  # a background job ignores SIGINT
stop diag_clean TERM
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
error_after "$onset_ns"
# (to the flight's end: then its drivers leave, and the group is DEGRADED, then STALE)
clean_end_ns=$((t0_clean + 15900000000))
clean_bad=$(awk -v end="$clean_end_ns" '/^diag / && / name=fdi\/clean / { split($2, a, "="); split($4, l, "=");
  if (a[2] < end && (l[2] == 1 || l[2] == 2)) print }' "$WORK/diag_clean.out" | head -3)
[ -z "$clean_bad" ] || fail "WARN or ERROR on the fault-free flight: $clean_bad"
grep -q 'level=0 name=fdi/clean' "$WORK/diag_clean.out" || fail "the fault-free flight was never OK"
accel_bad=$(awk -v end="$((t0 + 15900000000))" '/^diag / && / name=fdi\/quadrotor_mimu_accel / { split($2, a, "="); split($4, l, "=");
  if (a[2] < end && (l[2] == 1 || l[2] == 2)) print }' "$WORK/diag.out" | head -3)
[ -z "$accel_bad" ] || fail "WARN or ERROR of the accelerometers (no fault there): $accel_bad"
grep -q 'level=0 name=fdi/quadrotor_mimu_accel' "$WORK/diag.out" || fail "the accelerometer group was never OK"
# fdi_msgs: the health names the isolated axis; the calibration tracks before the onset
grep -Eq '^health .* group=quadrotor_mimu .*state=2 quantity=0 owner=fdi-service strategy=imu_array channels=12 isolated=imu2 y$' "$WORK/diag.out" ||
  fail "no ISOLATED health naming imu2 y on rt/fdi/quadrotor_mimu/health: $(grep '^health ' "$WORK/diag.out" | tail -n 2)"
calib=$(awk -v on="$onset_ns" '/^calib / && / group=quadrotor_mimu / && / state=2 / { split($2, a, "="); split($6, n, "=");
  if (a[2] < on && n[2] > 0) { c++; last = $0 } } END { if (c) print c " " last }' "$WORK/diag.out")
[ -n "$calib" ] || fail "no TRACKING calibration with estimates on rt/fdi/quadrotor_mimu/calibration before the onset"
# the paired accelerometers in the recovered IMU, after their calibration (6 s)
accel=$(awk -v from="$((t0 + 7000000000))" -v end="$((t0 + 15900000000))" '/^imu / { split($3, s, "="); if (s[2] < from || s[2] > end) next
    n++; split($8, a, "[=,]"); split($9, c, "[=,]")
    if (c[2] == -1) next
    if (!(c[2] > 0 && c[6] > 0 && c[10] > 0)) { bad++; next }
    given++; m[given] = sqrt(a[2] * a[2] + a[3] * a[3] + a[4] * a[4]) }
  END { if (!given) { print "none"; exit }
        for (i = 2; i <= given; i++) { x = m[i]; for (j = i - 1; j >= 1 && m[j] > x; j--) m[j + 1] = m[j]; m[j + 1] = x }
        printf "%d %d %d %.3f\n", n, given, bad, m[int((given + 1) / 2)] }' "$WORK/diag.out")
read -r imu_n accel_given accel_badcov accel_median <<<"$accel"
[ "$accel" != none ] || fail "no linear_acceleration in /fdi/quadrotor_mimu/imu after the accelerometers' calibration"
(( accel_badcov == 0 )) || fail "$accel_badcov IMU messages with an acceleration but no positive covariance diagonal"
(( accel_given * 10 >= imu_n * 9 )) || fail "linear_acceleration given in $accel_given of $imu_n IMU messages (90 % expected)"
awk -v m="$accel_median" 'BEGIN { exit !(m > 8.31 && m < 11.31) }' || fail "median |linear_acceleration| $accel_median m/s^2 (gravity, 9.81 +- 1.5, expected)"
iso_s=$(( (t_err - t0) / 1000000 ))  # ms after the recording's start
cmp=$(python3 "$(dirname "$0")/recovered_vs_clean.py" 120 "$WORK/diag.out" "$t0" "$WORK/diag_clean.out" "$t0_clean" \
  "$(awk -v m="$iso_s" 'BEGIN { print m / 1000 + 0.25 }')" 16) || fail "recovered_vs_clean.py failed: $cmp"
base=$(python3 "$(dirname "$0")/recovered_vs_clean.py" 120 "$WORK/diag.out" "$t0" "$WORK/diag_clean.out" "$t0_clean" 7 "$ONSET_S")
windows=$(sed 's/.*windows=\([0-9]*\).*/\1/' <<<"$cmp")
(( windows >= 10 )) || fail "only $windows 0.25 s windows of both recovered rates after the isolation: $cmp"
# In 0.25 s windows (the median of the paired differences per window): the median window within
# 1 deg/s on every axis; with imu2 kept, y would be 2.5 deg/s off in every window. Not every
# window: in this flight's fastest manoeuvres (rates swinging by 100 deg/s within 0.1 s) two
# replays of the same data on other clocks differ by up to 2-8 deg/s, before the fault as after
# it, more in some runs than in others (the units' time offsets as each run's calibration
# estimates them, times that acceleration); the share within 1 deg/s and the worst window are
# logged with the baseline before the onset, and docs/ros2.md has the numbers.
for a in x y z; do
  m=$(sed "s/.*median_$a=\([0-9.]*\).*/\1/" <<<"$cmp")
  awk -v m="$m" 'BEGIN { exit !(m <= 1.0) }' ||
    fail "after the isolation the recovered $a rate is not the fault-free flight's: $cmp (before the onset: $base)"
done
# the drivers' bad stamps are counted; nothing the clocks cannot make
last=$(grep '"type":"health","group_id":"quadrotor_mimu"' "$WORK/monitor.out" | tail -n 1)
for k in out_of_range unknown_channel conflicting; do
  [ "$(field "$last" "$k")" = 0 ] || fail "rejected $k = $(field "$last" "$k"): $last"
done
bad=$(( $(field "$last" out_of_order) + $(field "$last" duplicate) + $(field "$last" nan) + $(field "$last" inf) ))
(( bad > 0 )) || fail "no bad sample counted, though the drivers' clocks make some: $last"
log "PASS: ERROR 'ISOLATED: imu2 y' on /diagnostics $delay_ms ms after the onset, no WARN/ERROR before it nor on the fault-free flight nor of the accelerometers; fdi_msgs health ISOLATED imu2 y, $(cut -d' ' -f1 <<<"$calib") TRACKING calibrations before the onset; linear_acceleration in $accel_given of $imu_n IMU messages after 7 s, median |a| $accel_median m/s^2; recovered vs fault-free after the isolation: $cmp, before the onset: $base (deg/s, medians over 0.25 s); bad samples counted: $bad (out_of_order $(field "$last" out_of_order), duplicate $(field "$last" duplicate), nan $(field "$last" nan), inf $(field "$last" inf))"
