#!/usr/bin/env bash
# Persisted isolations and operator commands over DDS, unsecured (allow_unsecured_commands).
# GIVEN a service with a state directory and a step on gyro sensor 3 (channel_id 2) from 1.5 s
# to 4.5 s, isolated: the state file says so. WHEN the service is SIGKILLed and restarted,
# THEN its log restores the isolation from the file, its first health already has channel 2
# ISOLATED, the group is ISOLATED without a new detection and the estimate leaves channel 2 out.
# WHEN fdi-ctl clears it (the fault is over), THEN the reply is ACCEPTED, the state file lists
# nothing, health goes NOMINAL and channel 2 is back in the estimate. Refusals with their
# reasons (exit 1): a second clear, recalibrate on aux_sensor, switch to other hardware, switch
# to a group file whose plugin refuses its settings (the old strategy stays, and still isolates
# a second step, channel_id 0 at 20 s). switch to parity_glr: accepted, health names it, the
# isolation kept. Restarted without allow_unsecured_commands: refused, saying why; the isolation
# of channel 0 restored again.
# usage: restart_and_commands.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
CTL="$BUILD/bin/fdi-ctl"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
STATE="$WORK/state"
mkdir -p "$STATE"
service_config "$WORK/open.yaml" "$GROUP"   # no allow_unsecured_commands: commands refused
service_config "$WORK/service.yaml" "$GROUP"
cat >>"$WORK/service.yaml" <<YAML
  state_dir: state
  allow_unsecured_commands: true
YAML
cat >"$WORK/scenario.yaml" <<YAML
scenario:
  name: commands
  duration_s: 60
  real_time: true
  start_delay_s: 0
  seed: 11
  trajectory: thesis_eq_4_1
  groups:
    - id: gyro
      config: $GROUP
      faults:
        - {type: step, channel: 3, onset_s: 1.5, duration_s: 3.0, magnitude_deg_s: 0.1}
        - {type: step, channel: 1, onset_s: 20.0, magnitude_deg_s: 0.1}
YAML
# a group file for the same hardware whose plugin refuses its settings
sed -e "s|\.\./sensors/|$CONFIGS/sensors/|" -e 's|false_alarms_per_hour: .*|false_alarms_per_hour: -1|' \
  "$CONFIGS/groups/parity_glr.yaml" >"$WORK/broken.yaml"
STATE_FILE="$STATE/it-service.gyro.state"
# ctl NAME ARGS...: runs fdi-ctl, output in $WORK/NAME.ctl, status in CTL_STATUS
ctl() {
  local name=$1
  shift
  CTL_STATUS=0
  "$CTL" --domain "$DOMAIN" --timeout "${CTL_TIMEOUT:-10}" "$@" >"$WORK/$name.ctl" 2>&1 || CTL_STATUS=$?
  log "fdi-ctl $*: exit $CTL_STATUS: $(cat "$WORK/$name.ctl")"
}
isolated_line() { grep -E '^isolated( |$)' "$STATE_FILE" || true; }

start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 10
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
grep -q "isolations persisted in $STATE" "$WORK/service.err" || fail "no 'isolations persisted in' line"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
t_sim=$(date +%s%N)   # before the first epoch: elapsed since then bounds the scenario time from above
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"ISOLATED"' 15
t_iso=$(date +%s%N)   # the step (3.0 s) began before this, so it is over 3.0 s after it
[ "$(isolated_line)" = "isolated 2" ] || fail "state file: '$(isolated_line)', expected 'isolated 2'"

# ---- SIGKILL and restart: the isolation is back at once
lines=$(wc -l <"$WORK/monitor.out")
stop service KILL
t_restart=$(date +%s%N)
start service2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
first=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro"' 15)
grep -q '{"channel_id":2,"state":"ISOLATED"' <<<"$first" || fail "the restarted service's first health has no channel 2 ISOLATED: $first"
iso=$(wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"ISOLATED"' 10)
ms=$(( ($(field "$iso" received_ns) - t_restart) / 1000000 ))
grep -q '"isolated_channels":\[2\]' <<<"$iso" || fail "restored health: $iso"
grep -q "restored isolation of sensor 3 (channel_id 2) from $STATE_FILE, isolated at 20" "$WORK/service2.err" ||
  fail "no 'restored isolation' line"
tail -n +$((lines + 1)) "$WORK/monitor.out" | grep -q '"state":"FAULT_DETECTED"' && fail "the restored service detected the fault again"
rec=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"recovered","group_id":"gyro"' 10)
mask=$(field "$rec" channels_used_mask)
(( (mask & 4) == 0 )) || fail "the restored service's estimate uses channel 2 (mask $mask)"
log "restart: first health with channel 2 ISOLATED, group ISOLATED $ms ms after the restart, estimate mask $mask"

# ---- clear once the fault is over
while (( ($(date +%s%N) - t_iso) / 1000000 < 3500 )); do sleep 0.1; done
lines=$(wc -l <"$WORK/monitor.out")
ctl clear clear gyro --channel 2
[ "$CTL_STATUS" = 0 ] || fail "clear: exit $CTL_STATUS"
grep -q "it-service: clear gyro: ACCEPTED: released sensor 3 (channel_id 2)" "$WORK/clear.ctl" || fail "clear reply"
grep -q "sender as the service saw it: unauthenticated" "$WORK/clear.ctl" || fail "clear reply without the sender"
grep -q "command .* from an unauthenticated sender: CLEAR_ISOLATION group gyro channel_id 2: ACCEPTED" "$WORK/service2.err" ||
  fail "no command log line"
[ "$(isolated_line)" = "isolated" ] || fail "state file after the clear: '$(isolated_line)'"
wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"NOMINAL"' 10 >/dev/null
sleep 0.3
rec=$(tail -n 5 "$WORK/monitor.out" | grep '"type":"recovered"' | tail -n 1)
(( ($(field "$rec" channels_used_mask) & 4) != 0 )) || fail "channel 2 not back in the estimate: $rec"

# ---- refusals
ctl again clear gyro
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: nothing is isolated in group gyro" "$WORK/again.ctl" || fail "second clear"
ctl recal recalibrate gyro
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: group gyro's strategy aux_sensor does not calibrate" "$WORK/recal.ctl" || fail "recalibrate"
ctl other switch gyro "$CONFIGS/groups/five_main.yaml"
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: .*other hardware.*main channels 4 -> 5" "$WORK/other.ctl" || fail "switch to other hardware"
ctl broken switch gyro broken.yaml   # relative to the service's config directory
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: strategy aux_sensor still running: .*initialize failed: key 'false_alarms_per_hour'" "$WORK/broken.ctl" || fail "broken switch"
ctl nogroup clear accel
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: unknown group 'accel'" "$WORK/nogroup.ctl" || fail "unknown group"
CTL_TIMEOUT=2 ctl othername --service someone-else clear gyro
[ "$CTL_STATUS" = 3 ] || fail "a command for another service got a reply (exit $CTL_STATUS)"
(( ($(date +%s%N) - t_sim) / 1000000 < 19500 )) || fail "the refusals took too long: the second fault has begun"
# the old strategy still runs, and detects: the second step (channel_id 0 at 20 s)
lines=$(wc -l <"$WORK/monitor.out")
iso=$(wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"ISOLATED"' 20)
grep -q '"isolated_channels":\[0\]' <<<"$iso" && grep -q '"strategy":"aux_sensor"' <<<"$iso" || fail "second step: $iso"
[ "$(isolated_line)" = "isolated 0" ] || fail "state file: '$(isolated_line)'"

# ---- switch to parity_glr: same hardware, accepted, the isolation stays
lines=$(wc -l <"$WORK/monitor.out")
ctl switch switch gyro "$CONFIGS/groups/parity_glr.yaml"
[ "$CTL_STATUS" = 0 ] && grep -q "ACCEPTED: strategy aux_sensor -> parity_glr" "$WORK/switch.ctl" || fail "switch to parity_glr"
h=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro".*"strategy":"parity_glr"' 5)
grep -q '"isolated_channels":\[0\]' <<<"$h" || fail "the isolation did not stay across the switch: $h"
[ "$(isolated_line)" = "isolated 0" ] || fail "state file after the switch: '$(isolated_line)'"

# ---- restarted without allow_unsecured_commands: refused, saying why; isolation restored again
stop service2
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
start service3 "$SERVICE" --config "$WORK/open.yaml" --domain "$DOMAIN" --state-dir "$STATE"
wait_for "$WORK/service3.err" "restored isolation of sensor 1 \(channel_id 0\)" 10
ctl open clear gyro
[ "$CTL_STATUS" = 1 ] && grep -q "REFUSED: commands are refused on a domain without DDS Security" "$WORK/open.ctl" || fail "unsecured"
grep -q "allow_unsecured_commands" "$WORK/open.ctl" || fail "the refusal does not say how to allow them"
[ "$(isolated_line)" = "isolated 0" ] || fail "state file after a refused clear: '$(isolated_line)'"
stop sim
stop monitor
stop service3
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
clean_domain_shm
log "PASS: isolation persisted, back $ms ms after SIGKILL + restart; clear accepted and persisted; 6 refusals with reasons; switch to parity_glr kept the isolation; unsecured commands refused"
