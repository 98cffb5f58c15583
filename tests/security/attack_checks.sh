# What the attack tests share (sourced after tests/integration/lib.sh): the service, monitor and
# simulator on a steady turn, secured or not, and what the monitor saw during a forgery.
PYTHON=/usr/bin/python3   # Debian's, not a user's shim
[ -x "$PYTHON" ] || fail "needs $PYTHON (Debian's python3)"
ATTACK_GROUP="$CONFIGS/groups/aux_sensor.yaml"
TRUTH_DEG_S="0.1 0.2 0.3"   # steady_scenario's turn

# attack_setup off|on REPO_DIR SEED: service + monitor (--json, group gyro) + sim on a steady
# turn of the aux_sensor group; `on`: a PKI made in $WORK/pki for this domain, each process with
# its role's identity (MON_SEC holds the monitor's option, for more monitors). Returns once the
# group has been NOMINAL for 2 s.
attack_setup() {
  local security=$1 repo=$2 seed=$3 sim_sec=()
  MON_SEC=()
  service_config "$WORK/service.yaml" "$ATTACK_GROUP"
  steady_scenario "$WORK/scenario.yaml" attack 40 "$seed" "$ATTACK_GROUP"
  if [ "$security" = on ]; then
    bash "$repo/scripts/make-pki.sh" "$WORK/pki" --domain "$DOMAIN" >"$WORK/pki.log" 2>&1 || fail "make-pki.sh: $(tail -3 "$WORK/pki.log")"
    echo "  security: $WORK/pki/service.yaml" >>"$WORK/service.yaml"
    sim_sec=(--security "$WORK/pki/sensor.yaml")
    MON_SEC=(--security "$WORK/pki/monitor.yaml")
  fi
  start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
  start monitor "$MONITOR" --domain "$DOMAIN" --json --group gyro "${MON_SEC[@]}"
  start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet "${sim_sec[@]}"
  wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro","state":"NOMINAL"' 40  # (secured: the sim waits up to 30 s)
  wait_for "$WORK/monitor.out" '"type":"recovered","group_id":"gyro"' 10
  sleep 2   # a settled NOMINAL before the forgery
}

# late_joiner: a monitor started now (with MON_SEC) until it has printed health for 1 s (its
# secured discovery can take seconds on 2 busy cores), in $WORK/late.out.
late_joiner() {
  start late "$MONITOR" --domain "$DOMAIN" --json --group gyro "${MON_SEC[@]}"
  wait_for "$WORK/late.out" '"type":"health"' 20
  sleep 1
  stop late
}

attack_teardown() {
  stop sim
  stop monitor
  stop service
  [ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
}

# monitor_verdict FROM TO [LATE_OUT]: one line of key=value about the monitor's lines FROM..TO
# (the forgery), against the last health before them: states seen (forged health aside), the
# isolated channels, the channel reason bits OR-ed, conflicting sources on channel 0, the
# rejected counters that moved, forged health messages (seq >= 1000000 or strategy "forged"),
# recovered messages, the largest x shift of a NOMINAL estimate and the largest error against
# the turn; and a late joiner's health messages and forged ones (LATE_OUT, a monitor's --json).
monitor_verdict() {
  "$PYTHON" - "$WORK/monitor.out" "$1" "$2" "${3:-$WORK/none}" "$TRUTH_DEG_S" <<'PY' || fail "could not read the monitor's output"
import json, sys
path, lo, hi, late = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
lines = open(path).read().splitlines()
before = [m for m in (json.loads(l) for l in lines[:lo] if l.startswith("{")) if m["type"] == "health"]
window = [json.loads(l) for l in lines[lo:hi] if l.startswith("{")]
def forged(m): return m["type"] == "health" and (m["message_seq"] >= 1000000 or m["strategy"] == "forged")
health = [m for m in window if m["type"] == "health" and not forged(m)]
rec = [m for m in window if m["type"] == "recovered"]
base = before[-1]["rejected"] if before else {}
last = health[-1] if health else (before[-1] if before else None)
moved = {k: last["rejected"][k] - base.get(k, 0) for k in last["rejected"] if last["rejected"][k] != base.get(k, 0)} if last else {}
reasons = 0
for m in health:
    for c in m["channels"]: reasons |= c["reason_mask"]
conflict_ch0 = any(c["channel_id"] == 0 and c["reason_mask"] & 4096 for m in health for c in m["channels"])
truth = tuple(float(x) for x in sys.argv[5].split())
nominal_rec = [m for m in rec if m["state"] == "NOMINAL"]
dx = max((m["estimate"][0] - truth[0] for m in nominal_rec), default=0.0)
err = max((abs(m["estimate"][i] - truth[i]) for m in rec for i in range(3)), default=0.0)
late_forged = late_seen = 0
try:
    for l in open(late):
        if l.startswith("{"):
            m = json.loads(l)
            if m["type"] == "health":
                late_seen += 1
                late_forged += forged(m)
except FileNotFoundError:
    pass
print("states=%s isolated=%s reasons=0x%x conflict_ch0=%d moved=%s forged_health=%d recovered=%d nominal_recovered=%d "
      "max_dx_nominal=%.4f max_err=%.4f late_health=%d late_forged=%d" % (
    ",".join(sorted({m["state"] for m in health})) or "-", json.dumps(last["isolated_channels"] if last else [], separators=(",", ":")), reasons,
    conflict_ch0, json.dumps(moved, separators=(",", ":")), sum(forged(m) for m in window), len(rec), len(nominal_rec),
    dx, err, late_seen, late_forged))
PY
}

get() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p" <<<"$2"; }

# assert_nothing_reached VERDICT: the forgery reached no group and no reader.
assert_nothing_reached() {
  local verdict=$1 jitter st
  # Samples lost or late by starvation (2 cores shared with builds and benchmarks: seen as a
  # 200 ms deadline miss on every channel, STALE, then late samples counted out_of_order) are
  # not the forger's: such loss states, their reason bits (timeout, deadline, out of order,
  # warming up), incomplete epochs and up to 50 late samples are allowed. A forgery that got
  # through shows otherwise: FAULT_DETECTED/ISOLATED, duplicate/conflicting samples, hundreds
  # out_of_order (blind epochs from 0 at 100 Hz), a moved estimate.
  local states=",$(get states "$verdict"),"
  [[ "$states" == *,NOMINAL,* ]] || fail "never NOMINAL during the forgery: $(get states "$verdict")"
  for st in FAULT_DETECTED ISOLATED; do
    [[ "$states" != *,$st,* ]] || fail "state during the forgery: $(get states "$verdict") ($st: the forgery reached the group)"
  done
  jitter=$("$PYTHON" -c 'import json,sys; m=json.loads(sys.argv[1]); print(1 if set(m) <= {"out_of_order","incomplete_epochs"} and m.get("out_of_order", 0) <= 50 else 0)' "$(get moved "$verdict")")
  [ "$jitter" = 1 ] || fail "rejected-sample counters moved during the forgery: $(get moved "$verdict")"
  (( ($(get reasons "$verdict") & ~(1 | 2 | 128 | 2048)) == 0 )) || fail "reason bits raised during the forgery: $(get reasons "$verdict")"
  [ "$(get moved "$verdict")" = "{}" ] && [ "$states" = ",NOMINAL," ] ||
    log "(samples lost or late meanwhile, not the forger's: states $(get states "$verdict"), counters $(get moved "$verdict"), reasons $(get reasons "$verdict"))"
  [ "$(get forged_health "$verdict")" = 0 ] || fail "the secured monitor printed $(get forged_health "$verdict") forged health messages"
  (( $(get recovered "$verdict") > 100 )) || fail "too few recovered messages during the forgery: $(get recovered "$verdict")"
  awk -v e="$(get max_err "$verdict")" 'BEGIN { exit !(e < 0.05) }' || fail "recovered moved by $(get max_err "$verdict") deg/s"
  if grep -E "isolated sensor|FAULT_DETECTED" "$WORK/service.err"; then fail "the service alarmed during the forgery"; fi
}
