#!/usr/bin/env bash
# Where isolations persist and what the service does with a state file it cannot use.
# GIVEN a state file written by a service that isolated gyro channel 2 (aux_sensor: 4 mains + 1
# helper), WHEN the group's config changes to other hardware (five_main), THEN the isolation is
# released with a warn line naming what changed, and the file says so. WHEN the file is edited
# (or torn), THEN fdi-service refuses to start: exit 2, one line naming the file and what to do.
# Without state_dir, --state-dir or $STATE_DIRECTORY: one warn line, persistence off (nothing
# written); $STATE_DIRECTORY alone is used; --state-dir overrides state_dir.
# usage: state_files.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
unset STATE_DIRECTORY
AUX="$CONFIGS/groups/aux_sensor.yaml"
STATE="$WORK/state"
mkdir -p "$STATE" "$WORK/sd" "$WORK/other"
STATE_FILE="$STATE/it-service.gyro.state"
service_config "$WORK/aux.yaml" "$AUX"
echo "  state_dir: state" >>"$WORK/aux.yaml"
service_config "$WORK/five.yaml" "$CONFIGS/groups/five_main.yaml"
echo "  state_dir: state" >>"$WORK/five.yaml"
service_config "$WORK/plain.yaml" "$AUX"
step_scenario "$WORK/scenario.yaml" state-files 4 19 "$AUX" 3 0.5
start service "$SERVICE" --config "$WORK/aux.yaml" --domain "$DOMAIN"
wait_for "$WORK/service.err" "group gyro: STALE \(waiting for samples\)" 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$STATE_FILE" '^isolated 2$' 15
stop sim
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
cp "$STATE_FILE" "$WORK/good.state"

# other hardware under the same group id: released, saying what changed; the file says so
start five "$SERVICE" --config "$WORK/five.yaml" --domain "$DOMAIN"
wait_for "$WORK/five.err" "group gyro: STALE \(waiting for samples\)" 15
stop five
grep -q "\[warning\] group gyro: the isolations persisted in $STATE_FILE (sensor 3 (channel_id 2)) are released: the group's hardware changed since (main channels 4 -> 5; helper channels 1 -> 0)" "$WORK/five.err" ||
  fail "no release line: $(grep -i persisted "$WORK/five.err")"
grep -qE '^isolated$' "$STATE_FILE" && grep -qE '^mains 5$' "$STATE_FILE" || fail "the state file was not rewritten: $(cat "$STATE_FILE")"
grep -q "restored isolation" "$WORK/five.err" && fail "an isolation restored onto other hardware"

# an edited file: refused at start, exit 2, one line
sed 's/^isolated 2$/isolated 1/' "$WORK/good.state" >"$STATE_FILE"
st=0
timeout 20 "$SERVICE" --config "$WORK/aux.yaml" --domain "$DOMAIN" >"$WORK/edited.out" 2>"$WORK/edited.err" || st=$?
[ "$st" = 2 ] || fail "fdi-service with an edited state file exited $st (expected 2)"
line=$(grep -v 'isolations persisted in' "$WORK/edited.err")
[ "$(wc -l <<<"$line")" = 1 ] || fail "more than one error line: $line"
grep -q "^fdi-service: state file $STATE_FILE: checksum mismatch (torn or edited).*remove the file" <<<"$line" || fail "error line: $line"
# a torn one (cut short)
head -c 60 "$WORK/good.state" >"$STATE_FILE"
st=0
timeout 20 "$SERVICE" --config "$WORK/aux.yaml" --domain "$DOMAIN" >/dev/null 2>"$WORK/torn.err" || st=$?
[ "$st" = 2 ] && grep -q "state file $STATE_FILE: no checksum line" "$WORK/torn.err" || fail "torn file: exit $st: $(cat "$WORK/torn.err")"
log "edited: $line"

# where: none given -> one warn line; $STATE_DIRECTORY; --state-dir over state_dir
start plain "$SERVICE" --config "$WORK/plain.yaml" --domain "$DOMAIN"
wait_for "$WORK/plain.err" "waiting for samples" 15
stop plain
[ "$(grep -c 'isolations are not persisted' "$WORK/plain.err")" = 1 ] || fail "no single 'not persisted' warn line"
grep -q '\[warning\] isolations are not persisted' "$WORK/plain.err" || fail "the 'not persisted' line is not a warning"
STATE_DIRECTORY="$WORK/sd" start sd "$SERVICE" --config "$WORK/plain.yaml" --domain "$DOMAIN"
wait_for "$WORK/sd.err" "isolations persisted in $WORK/sd\$" 15
stop sd
cp "$WORK/good.state" "$STATE_FILE"
start over "$SERVICE" --config "$WORK/aux.yaml" --domain "$DOMAIN" --state-dir "$WORK/other"
wait_for "$WORK/over.err" "isolations persisted in $WORK/other\$" 15
stop over
grep -q "restored isolation" "$WORK/over.err" && fail "--state-dir did not override state_dir"
clean_domain_shm
log "PASS: released on other hardware (named), edited and torn files refused (exit 2, one line), not persisted / \$STATE_DIRECTORY / --state-dir"
