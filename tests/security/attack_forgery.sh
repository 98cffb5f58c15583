#!/usr/bin/env bash
# The three forgeries (docs/security.md) by a third-party participant (fdi-forger, no credentials), against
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
source "$(dirname "$0")/attack_checks.sh"
[ -x "$FORGER" ] || fail "no $FORGER (target fdi-forger)"
FORGE_S=6
attack_setup "$SECURITY" "$REPO" 7
from=$(wc -l <"$WORK/monitor.out")
forge=(--domain "$DOMAIN" --mode "$MODE")
case "$MODE" in
  channel) forge+=(--channel 0 --lead 2 --offset 1.0) ;;
  shift) forge+=(--lead 2 --shift 0.5 0 0 --group-config "$ATTACK_GROUP") ;;
  health) forge+=(--channel 0 --period-ms 100) ;;
  *) fail "unknown mode $MODE" ;;
esac
[ "$SECURITY" = on ] && [ "$MODE" != health ] && forge+=(--blind-from-epoch 0)
log "forging ($MODE, security $SECURITY) for $FORGE_S s"
start forger "$FORGER" "${forge[@]}"
sleep 3
[ "$MODE" = health ] && late_joiner
sleep $((FORGE_S - 3))
stop forger
[ "$STOP_STATUS" = 0 ] || fail "fdi-forger exited with $STOP_STATUS"
sleep 0.5
to=$(wc -l <"$WORK/monitor.out")
attack_teardown
summary=$(grep 'forger: summary' "$WORK/forger.out") || fail "the forger printed no summary"
log "$summary"

verdict=$(monitor_verdict "$from" "$to" "$WORK/late.out")
log "monitor during the forgery: $verdict"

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
assert_nothing_reached "$verdict"   # ... and nothing it wrote reached any group or any reader
if [ "$MODE" = health ]; then
  (( $(get late_health "$verdict") > 0 )) || fail "the secured late joiner got no health at all"
  [ "$(get late_forged "$verdict")" = 0 ] || fail "the secured late joiner got forged health"
fi
log "PASS: secured, the unauthenticated $MODE forger matched nothing and its $(get written "$summary") messages changed nothing"
