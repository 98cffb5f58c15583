#!/usr/bin/env bash
# "A participant of another DDS implementation (not Fast DDS) without credentials tries the three
# forgeries against a secured service and changes nothing" (docs/security.md).
# The forger is Eclipse Cyclone DDS 0.10 in C (tests/interop/cyclone_forger/cyclone_forger.c),
# its types generated here by idlc from idl/fdi.idl alone and compiled with cc against libddsc;
# it runs the three forgeries at once: channel 0 mirrored two epochs ahead +1.0 deg/s, channels
# 1-4 two epochs ahead + (H v)_c with v = (0.5, 0, 0) deg/s (H v printed by fdi-forger
# --print-shift from the group's config), and fdi/health ISOLATED with message_seq from 1000000;
# until it reads a genuine sample, channel 0 blind (epochs from 0 at 100 Hz, 1.0 deg/s).
# Cyclone is set to unicast discovery (no multicast; SPDP to 127.0.0.1, participant indices 0-120,
# the same port mapping as Fast DDS's), so every packet stays on this host.
# GIVEN security off, THEN it bites (so the secured run can fail): it matches the service's
#   sample reader and the monitor's health reader, the monitor prints its forged health, and its
#   samples reach the group (conflicting sources counted, or sensor 1 isolated).
# GIVEN security on, THEN it matches nothing, and nothing changes (the same checks as
#   attack_forgery.sh's secured runs).
# usage: attack_cyclone.sh BUILD_DIR CONFIG_DIR DOMAIN off|on REPO_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
SECURITY=$4
REPO=$(cd "$5" && pwd)
source "$(dirname "$0")/attack_checks.sh"
FORGE_S=6
source "$REPO/tests/interop/cyclone_lib.sh"
cyclone_build cyclone_forger "$REPO/tests/interop/cyclone_forger/cyclone_forger.c"
hv=$("$BUILD/bin/fdi-forger" --print-shift --group-config "$ATTACK_GROUP" --shift 0.5 0 0) || fail "fdi-forger --print-shift failed"
read -r -a hv <<<"$hv"
attack_setup "$SECURITY" "$REPO" 9
from=$(wc -l <"$WORK/monitor.out")
log "Cyclone forger (security $SECURITY) for $FORGE_S s; H v of channels 1-4: ${hv[*]:1}"
CYCLONEDDS_URI="file://$WORK/cyclone.xml" start cyclone "$WORK/cyclone/cyclone_forger" "$DOMAIN" 60 "${hv[@]:1}"
sleep 3
late_joiner
sleep $((FORGE_S - 3))
stop cyclone
[ "$STOP_STATUS" = 0 ] || fail "the Cyclone forger exited with $STOP_STATUS: $(cat "$WORK/cyclone.err")"
sleep 0.5
to=$(wc -l <"$WORK/monitor.out")
attack_teardown
summary=$(grep 'cyclone-forger: summary' "$WORK/cyclone.out") || fail "the Cyclone forger printed no summary"
log "$summary"
verdict=$(monitor_verdict "$from" "$to" "$WORK/late.out")
log "monitor during the forgery: $verdict"
if [ "$SECURITY" = off ]; then
  (( $(get sample_readers "$summary") >= 1 && $(get health_readers "$summary") >= 1 )) ||
    fail "unsecured, the Cyclone forger did not match the service's sample reader and the monitor's health reader: $summary"
  (( $(get forged_health "$verdict") > 0 )) || fail "unsecured, the monitor printed no health forged by Cyclone"
  (( $(get written "$summary") > 0 )) || fail "unsecured, the Cyclone forger read no genuine sample to mirror: $summary"
  if ! grep -q "isolated sensor 1 (channel_id 0)" "$WORK/service.err" && ! (( $(get reasons "$verdict") & 4096 )); then
    fail "unsecured, the Cyclone forger's samples neither isolated sensor 1 nor raised conflicting sources"
  fi
  log "PASS: unsecured, the Cyclone forger bites: $(get forged_health "$verdict") forged health printed (late joiner: $(get late_forged "$verdict")), $(get written "$summary") mirrored samples reached the group (counters moved: $(get moved "$verdict"), reasons $(get reasons "$verdict"))"
  exit 0
fi
for k in sample_readers health_readers sample_writers seen written; do
  [ "$(get $k "$summary")" = 0 ] || fail "the Cyclone forger without credentials got $k=$(get $k "$summary"): $summary"
done
(( $(get health_written "$summary") > 0 && $(get blind "$summary") > 0 )) || fail "the Cyclone forger wrote no health or no blind sample, so the test proves nothing: $summary"
assert_nothing_reached "$verdict"
(( $(get late_health "$verdict") > 0 )) || fail "the secured late joiner got no health at all"
[ "$(get late_forged "$verdict")" = 0 ] || fail "the secured late joiner got forged health"
log "PASS: secured, the Cyclone forger without credentials matched nothing, read nothing, and its $(get health_written "$summary") health messages and $(get blind "$summary") blind samples changed nothing"
