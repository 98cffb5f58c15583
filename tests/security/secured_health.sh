#!/usr/bin/env bash
# GIVEN a PKI from scripts/make-pki.sh, WHEN the service (its config's `security:` naming the
# service role's file), the simulator (sensor role) and a monitor (monitor role) run secured and
# gyro sensor 2 steps, THEN the authenticated monitor gets the health (sensor 2 ISOLATED) and
# the recovered estimates, while an UNSECURED monitor on the same domain receives nothing at
# all: DDS Security is really on (no unauthenticated participant, encrypted discovery).
# usage: secured_health.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
MAKE_PKI="$(cd "$(dirname "$0")/../.." && pwd)/scripts/make-pki.sh"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
bash "$MAKE_PKI" "$WORK/pki" --domain "$DOMAIN" 2>/dev/null
service_config "$WORK/service.yaml" "$GROUP"
echo "  security: $WORK/pki/service.yaml" >>"$WORK/service.yaml"
step_scenario "$WORK/scenario.yaml" secured 5 15 "$GROUP" 2 1.5
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --security "$WORK/pki/monitor.yaml"
start plain "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/service.err" "on domain $DOMAIN" 20
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet --security "$WORK/pki/sensor.yaml"
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
sleep 0.5
stop plain
[ "$STOP_STATUS" = 0 ] || fail "the unsecured fdi-monitor exited with $STOP_STATUS (it must run to the end)"
plain=$(grep -c '"type"' "$WORK/plain.out" || true)
[ "$plain" = 0 ] || fail "the unsecured monitor received $plain messages: $(grep -m1 '"type"' "$WORK/plain.out")"
stop monitor
[ "$STOP_STATUS" = 0 ] || fail "the secured fdi-monitor exited with $STOP_STATUS"
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"

iso=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$WORK/monitor.out" || true)
[ -n "$iso" ] || fail "the secured monitor saw no ISOLATED health"
[ "$(field "$iso" isolated_channel)" = 1 ] || fail "the secured monitor saw channel $(field "$iso" isolated_channel) isolated: $iso"
recovered=$(grep -c '"type":"recovered","group_id":"gyro"' "$WORK/monitor.out" || true)
[ "$recovered" -ge 200 ] || fail "the secured monitor got only $recovered recovered estimates"
log "PASS: secured monitor got ISOLATED (sensor 2) and $recovered recovered estimates; the unsecured monitor got 0 messages"
