# The ROS 2 tests' shared check (sourced after tests/integration/lib.sh).
# error_after ONSET_NS: the first ERROR status `ISOLATED: imu2 y` of group quadrotor_mimu in
# $WORK/diag.out (tests/ros2/cyclone_ros2_reader.c's lines) came 0..1500 ms after ONSET_NS, and
# no WARN or ERROR of that group before ONSET_NS; sets t_err (its reception, ns) and delay_ms.
error_after() {
  local onset_ns=$1 err early
  err=$(grep -m1 'level=2 name=fdi/quadrotor_mimu hardware_id=quadrotor_mimu message=ISOLATED: imu2 y' "$WORK/diag.out") ||
    fail "no ERROR status naming imu2 y: $(grep -o 'level=[12] .*message=[^|]*' "$WORK/diag.out" | head -3)"
  t_err=$(sed 's/.*t_ns=\([0-9]*\).*/\1/' <<<"$err")
  delay_ms=$(( (t_err - onset_ns) / 1000000 ))
  (( delay_ms >= 0 && delay_ms <= 1500 )) || fail "the ERROR status came $delay_ms ms after the onset (at most 1500)"
  early=$(awk -v on="$onset_ns" '/^diag / && / name=fdi\/quadrotor_mimu / { split($2, a, "="); split($4, l, "=");
    if (a[2] < on && (l[2] == 1 || l[2] == 2)) print }' "$WORK/diag.out" | head -3)
  [ -z "$early" ] || fail "WARN or ERROR before the onset: $early"
}
