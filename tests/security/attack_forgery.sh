#!/usr/bin/env bash
# Issue 15's three forgeries by a third-party participant (fdi-forger, no credentials), against
# service + simulator + monitor on one domain, steady turn (0.1, 0.2, 0.3) deg/s, aux_sensor group:
#   channel  mirrors gyro channel 0 two epochs ahead +1.0 deg/s
#   shift    mirrors all five channels two epochs ahead + H v, v = (0.5, 0, 0) deg/s
#   health   writes fdi/health ISOLATED, message_seq from 1000000, every 100 ms
# GIVEN security off, THEN the forgery bites (this is what makes the secured run able to fail):
#   channel: sensor 1 isolated (or, since conflicting sources are detected, channel 0 flagged
#   REASON_CONFLICTING_SOURCES); shift: fdi/recovered moved by >= 0.4 deg/s in x with no alarm
#   (or REASON_CONFLICTING_SOURCES raised); health: the monitor (and a late joiner) print it.
# GIVEN security on (service, sim, monitor with their roles' files, PKI made here), THEN the
# forger matches no reader and no writer, and nothing changes: state NOMINAL throughout, no
# reason bit and no rejected-sample counter moves (but by a late genuine sample or three), recovered within 0.05 deg/s of the turn, no
# forged health at the monitor nor at a late joiner. In the secured run the sample forgers also
# write blind (epochs from 0 at 100 Hz), since a forger that reads nothing would.
# usage: attack_forgery.sh BUILD_DIR CONFIG_DIR DOMAIN channel|shift|health off|on REPO_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
MODE=$4
SECURITY=$5
REPO=$(cd "$6" && pwd)
FORGER="$BUILD/bin/fdi-forger"
PYTHON=/usr/bin/python3   # Debian's, not a user's shim
[ -x "$PYTHON" ] || fail "needs $PYTHON (Debian's python3)"
[ -x "$FORGER" ] || fail "no $FORGER (target fdi-forger)"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
FORGE_S=6
service_config "$WORK/service.yaml" "$GROUP"
steady_scenario "$WORK/scenario.yaml" attack 40 7 "$GROUP"
SIM_SEC=() MON_SEC=()
if [ "$SECURITY" = on ]; then
  bash "$REPO/scripts/make-pki.sh" "$WORK/pki" --domain "$DOMAIN" >"$WORK/pki.log" 2>&1 || fail "make-pki.sh: $(tail -3 "$WORK/pki.log")"
  echo "  security: $WORK/pki/service.yaml" >>"$WORK/service.yaml"
  SIM_SEC=(--security "$WORK/pki/sensor.yaml")
  MON_SEC=(--security "$WORK/pki/monitor.yaml")
fi
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --group gyro "${MON_SEC[@]}"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet "${SIM_SEC[@]}"
wait_for "$WORK/monitor.out" '"type":"health","group":"gyro","state":"NOMINAL"' 20
wait_for "$WORK/monitor.out" '"type":"recovered","group":"gyro"' 10
sleep 2   # a settled NOMINAL before the forgery
from=$(wc -l <"$WORK/monitor.out")
forge=(--domain "$DOMAIN" --mode "$MODE")
case "$MODE" in
  channel) forge+=(--channel 0 --lead 2 --offset 1.0) ;;
  shift) forge+=(--lead 2 --shift 0.5 0 0 --group-config "$GROUP") ;;
  health) forge+=(--channel 0 --period-ms 100) ;;
  *) fail "unknown mode $MODE" ;;
esac
[ "$SECURITY" = on ] && [ "$MODE" != health ] && forge+=(--blind-from-epoch 0)
log "forging ($MODE, security $SECURITY) for $FORGE_S s"
start forger "$FORGER" "${forge[@]}"
sleep 3
[ "$MODE" = health ] && start late "$MONITOR" --domain "$DOMAIN" --json --group gyro --duration 2 "${MON_SEC[@]}"
sleep $((FORGE_S - 3))
stop forger
[ "$STOP_STATUS" = 0 ] || fail "fdi-forger exited with $STOP_STATUS"
[ "$MODE" = health ] && wait_exit late 10
sleep 0.5
to=$(wc -l <"$WORK/monitor.out")
stop sim
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
summary=$(grep 'forger: summary' "$WORK/forger.out") || fail "the forger printed no summary"
log "$summary"
log "forger lines: $(grep -c . "$WORK/forger.out")"

# What the monitor saw during the forgery (lines from..to), against the last health before it.
verdict=$("$PYTHON" - "$WORK/monitor.out" "$from" "$to" "${WORK}/late.out" <<'PY'
import json, sys
path, lo, hi, late = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
lines = open(path).read().splitlines()
before = [m for m in (json.loads(l) for l in lines[:lo] if l.startswith("{")) if m["type"] == "health"]
window = [json.loads(l) for l in lines[lo:hi] if l.startswith("{")]
def forged(m): return m["type"] == "health" and (m["seq"] >= 1000000 or m["strategy"] == "forged")
health = [m for m in window if m["type"] == "health" and not forged(m)]
rec = [m for m in window if m["type"] == "recovered"]
base = before[-1]["rejected"] if before else {}
last = health[-1] if health else (before[-1] if before else None)
moved = {k: last["rejected"][k] - base.get(k, 0) for k in last["rejected"] if last["rejected"][k] != base.get(k, 0)} if last else {}
reasons = 0
for m in health:
    for c in m["channels"]: reasons |= c["reasons"]
conflict_ch0 = any(c["id"] == 0 and c["reasons"] & 4096 for m in health for c in m["channels"])
truth = (0.1, 0.2, 0.3)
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
) || fail "could not read the monitor's output"
log "monitor during the forgery: $verdict"
get() { sed -n "s/.*\b$1=\([^ ]*\).*/\1/p" <<<"$2"; }

if [ "$SECURITY" = off ]; then
  case "$MODE" in
    channel)
      if grep -q "group gyro: isolated sensor 1 (channel_id 0)" "$WORK/service.err"; then
        log "PASS: unsecured, the channel forgery isolated healthy sensor 1: $(grep -m1 'isolated sensor 1' "$WORK/service.err")"
      elif [ "$(get conflict_ch0 "$verdict")" = 1 ]; then
        log "PASS: unsecured, the channel forgery was noticed as conflicting sources on channel 0"
      else
        fail "unsecured, the channel forgery neither isolated sensor 1 nor raised conflicting sources: the forger does not bite"
      fi ;;
    shift)
      if (( $(get reasons "$verdict") & 4096 )); then
        log "PASS: unsecured, the shift forgery was noticed: REASON_CONFLICTING_SOURCES (reasons $(get reasons "$verdict")); recovered moved by $(get max_dx_nominal "$verdict") deg/s in x meanwhile"
      elif awk -v d="$(get max_dx_nominal "$verdict")" 'BEGIN { exit !(d >= 0.4) }' && [ "$(get states "$verdict")" = NOMINAL ]; then
        log "PASS: unsecured, the shift forgery moved fdi/recovered by $(get max_dx_nominal "$verdict") deg/s in x, NOMINAL throughout"
      else
        fail "unsecured, the shift forgery neither moved the estimate unnoticed nor raised conflicting sources"
      fi ;;
    health)
      (( $(get forged_health "$verdict") > 0 )) || fail "unsecured, the monitor printed no forged health: the forger does not bite"
      (( $(get late_forged "$verdict") > 0 )) || fail "unsecured, the late joiner got no forged health"
      log "PASS: unsecured, the monitor printed $(get forged_health "$verdict") forged health messages, the late joiner $(get late_forged "$verdict")" ;;
  esac
  exit 0
fi

# Secured: the unauthenticated forger discovered nothing ...
for k in 'readers_matched_max\[fdi/sample\]' 'readers_matched_max\[fdi/health\]' sample_writers_matched_max; do
  v=$(sed -n "s|.* $k=\([0-9]*\).*|\1|p" <<<"$summary")
  [ "$v" = 0 ] || fail "the unauthenticated forger matched $v ($k): $summary"
done
(( $(get written "$summary") > 0 )) || fail "the forger wrote nothing, so the test proves nothing: $summary"
# ... and nothing it wrote reached any group or any reader.
[ "$(get states "$verdict")" = NOMINAL ] || fail "state during the forgery: $(get states "$verdict") (want NOMINAL only)"
# A genuine sample late by scheduling on 2 busy cores (seen once in 20 runs: out_of_order 1,
# incomplete_epochs 1) is not the forger's: up to 3 such, with their reason bits, are allowed;
# a forgery that got through moves the counters by hundreds (blind epochs from 0 at 100 Hz).
jitter=$("$PYTHON" -c 'import json,sys; m=json.loads(sys.argv[1]); print(1 if set(m) <= {"out_of_order","incomplete_epochs"} and all(v <= 3 for v in m.values()) else 0)' "$(get moved "$verdict")")
[ "$jitter" = 1 ] || fail "rejected-sample counters moved during the forgery: $(get moved "$verdict")"
(( ($(get reasons "$verdict") & ~(1 | 2 | 128 | 2048)) == 0 )) || fail "reason bits raised during the forgery: $(get reasons "$verdict")"
[ "$(get moved "$verdict")" = "{}" ] || log "(a late genuine sample meanwhile: $(get moved "$verdict"), reasons $(get reasons "$verdict"))"
[ "$(get forged_health "$verdict")" = 0 ] || fail "the secured monitor printed $(get forged_health "$verdict") forged health messages"
(( $(get recovered "$verdict") > 100 )) || fail "too few recovered messages during the forgery: $(get recovered "$verdict")"
awk -v e="$(get max_err "$verdict")" 'BEGIN { exit !(e < 0.05) }' || fail "recovered moved by $(get max_err "$verdict") deg/s"
if [ "$MODE" = health ]; then
  (( $(get late_health "$verdict") > 0 )) || fail "the secured late joiner got no health at all"
  [ "$(get late_forged "$verdict")" = 0 ] || fail "the secured late joiner got forged health"
fi
if grep -E "isolated sensor|FAULT_DETECTED" "$WORK/service.err"; then fail "the service alarmed during the forgery"; fi
log "PASS: secured, the unauthenticated $MODE forger matched nothing and its $(get written "$summary") messages changed nothing"
