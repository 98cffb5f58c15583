#!/usr/bin/env bash
# GIVEN the service configured with one strategy's group file (config only, no rebuild),
# WHEN the simulator steps gyro sensor 3 by 0.1 deg/s,
# THEN health goes FAULT_DETECTED -> ISOLATED with sensor 3 (channel_id 2), the recovered
# output continues without it, and everything shuts down cleanly leaving no shared memory.
# usage: e2e_strategy.sh BUILD_DIR CONFIG_DIR DOMAIN GROUP_NAME (configs/groups/GROUP_NAME.yaml)
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/$4.yaml"
[ -f "$GROUP" ] || fail "no group file $GROUP"
STRATEGY=$(sed -n '/^ *plugin:/{s/^ *plugin: *\([a-z_0-9]*\).*/\1/p;q;}' "$GROUP")   # the plugin the group names
[ -n "$STRATEGY" ] || fail "no plugin named in $GROUP"
service_config "$WORK/service.yaml" "$GROUP"
# after parity_glr's 5 s calibration
step_scenario "$WORK/scenario.yaml" e2e-$4 9 5 "$GROUP" 3 6.0
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15   # discovery done both ways
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro","state":"ISOLATED"' 5
sleep 0.5
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS on SIGINT"
grep -q "stopped cleanly" "$WORK/service.err" || fail "no clean-stop line in the service log"

# FAULT_DETECTED lasts a few epochs; health is KEEP_LAST 1 per group (the current state), so a
# subscriber may not see that transient state on a loaded machine: the service's log has it.
grep -q "NOMINAL -> FAULT_DETECTED" "$WORK/service.err" || fail "no NOMINAL -> FAULT_DETECTED in the service log"
iso=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$WORK/monitor.out")
[ "$(field "$iso" isolated_channel)" = 2 ] || fail "isolated channel $(field "$iso" isolated_channel), expected 2: $iso"
[ "$(field "$iso" strategy)" = "$STRATEGY" ] || fail "strategy $(field "$iso" strategy) in health"
grep -q '{"channel_id":2,"state":"ISOLATED"' <<<"$iso" || fail "channel 2 not ISOLATED in health: $iso"
# the fault estimate in health: parity_glr estimates one (a 0.1 deg/s step in channel_id 2
# from epoch 600 = 6 s), the thesis's strategies make none
if [ "$STRATEGY" = parity_glr ]; then
  grep -q '"fault":{"channel_id":2,"fault_class":"step"' <<<"$iso" || fail "no step estimate for channel_id 2 in health: $iso"
  onset=$(field "$iso" onset_epoch)
  mag=$(field "$iso" magnitude)
  awk -v k="$onset" -v m="$mag" 'BEGIN { exit !(k >= 598 && k <= 602 && m > 0.09 && m < 0.11) }' ||
    fail "fault estimate onset epoch $onset, size $mag (expected 600, 0.1)"
  grep -q "fault estimate: step in channel_id 2" "$WORK/service.err" || fail "no fault-estimate line in the service log"
else
  grep -q '"fault":{"channel_id":-1,"fault_class":"none"' <<<"$iso" || fail "a fault estimate from $STRATEGY, which makes none: $iso"
fi
delay=$(field "$iso" isolation_delay_s)
awk -v d="$delay" 'BEGIN { exit !(d >= 0 && d < 2.0) }' || fail "isolation delay $delay s"
# recovered output after the isolation: no channel 2, finite, still published
after=$(grep '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" | grep -c '"state":"ISOLATED"' || true)
[ "$after" -ge 100 ] || fail "only $after recovered estimates after the isolation"
last=$(grep '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" | tail -n 1)
mask=$(field "$last" channels_used_mask)
(( (mask & 4) == 0 )) || fail "channel 2 still used after isolation (mask $mask)"
grep -q '"estimate":\[[^]]*null' "$WORK/monitor.out" && fail "a non-finite estimate was published"
leftover=$(new_shm_files)
[ -z "$leftover" ] || fail "shared-memory files left after a clean shutdown: $leftover"
log "PASS $4 ($STRATEGY): sensor 3 isolated $delay s after detection; $after estimates after; mask $mask"
