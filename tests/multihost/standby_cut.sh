#!/usr/bin/env bash
# Hot standby across hosts. GIVEN fdi-sim on h1, a primary fdi-service on h2 (ownership strength
# 20), a standby on h3 (10) and fdi-monitor on h4, gyro sensor 3 isolated after a step (latched),
# WHEN h2's link is cut for 3 s, THEN the monitor on h4 keeps receiving health, now from the
# standby, within the failover lease (the service's participant lease) plus two heartbeats, and every health and estimate
# it gets during the cut says the group is served (ISOLATED, channel_id 2 out); nothing crashes.
# WHEN the link is restored, THEN the primary owns the group's outputs again, ISOLATED 2 s later
# (the health samples other than that, from the primary that had lost the samples, are counted).
# usage: standby_cut.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
source "$(dirname "$0")/netns.sh"
netns_require
make_hosts 4
GROUP="$CONFIGS/groups/aux_sensor.yaml"
HEARTBEAT_MS=500
LEASE_MS=1000   # lib.sh's service_config: liveliness_lease_ms (if the service logs no failover lease)
CUT_S=3
instance_config() {  # instance_config FILE NAME STRENGTH
  service_config "$1" "$GROUP" "$HEARTBEAT_MS"
  sed -i "s/name: it-service/name: $2/" "$1"
  printf '  ownership_strength: %s\n' "$3" >>"$1"
}
instance_config "$WORK/primary.yaml" primary 20
instance_config "$WORK/standby.yaml" standby 10
step_scenario "$WORK/scenario.yaml" multihost-standby 40 29 "$GROUP" 1.5
# health_rows LINE: "received_ns from state [isolated_channels]" of the health after line LINE
health_rows() {
  tail -n +$(($1 + 1)) "$WORK/monitor.out" | grep '"type":"health","group_id":"gyro"' |
    sed -E 's/.*"state":"([A-Z_]+)".*"received_ns":([0-9]+).*"isolated_channels":\[([0-9,]*)\].*"from":"([^"]*)".*/\2 \4 \1 [\3]/'
}
start_on primary h2 "$SERVICE" --config "$WORK/primary.yaml" --domain "$DOMAIN"
start_on standby h3 "$SERVICE" --config "$WORK/standby.yaml" --domain "$DOMAIN"
start_on monitor h4 "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 20
start_on sim h1 "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 2 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"ISOLATED".*"from":"primary"' 20
wait_for "$WORK/standby.err" "isolated sensor 3 \(channel_id 2\)|adopted the isolation of sensor 3" 10
no_domain_shm
sleep 1

# ---- h2 (the primary) cut off
lines=$(wc -l <"$WORK/monitor.out")
t_cut=$(date +%s%N)
cut h2
log "h2 (primary) cut"
first=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro".*"from":"standby"' 10)
last_primary=$(head -n "$lines" "$WORK/monitor.out" | grep '"type":"health","group_id":"gyro".*"from":"primary"' | tail -n 1)
gap_ms=$(( ($(field "$first" received_ns) - $(field "$last_primary" received_ns)) / 1000000 ))
# the standby notices the primary gone at its participant's lease (logged by the service as its
# failover lease), then publishes at once; a heartbeat period before, and slack for a loaded machine
FAILOVER_MS=$(grep -oE 'failover lease [0-9]+ ms' "$WORK/standby.err" | grep -oE '[0-9]+' || echo "$LEASE_MS")
(( gap_ms <= FAILOVER_MS + 2 * HEARTBEAT_MS + 500 )) ||
  fail "health gap of $gap_ms ms across the cut (failover lease $FAILOVER_MS ms, heartbeat $HEARTBEAT_MS ms)"
while (( ($(date +%s%N) - t_cut) / 1000000 < CUT_S * 1000 )); do sleep 0.05; done
t_restore=$(date +%s%N)
during=$(health_rows "$lines")
n_standby=$(grep -c ' standby ' <<<"$during" || true)
bad=$(awk '$3 != "ISOLATED" || $4 != "[2]"' <<<"$during")
[ -z "$bad" ] || fail "health during the cut says the group is not served as before: $bad"
(( n_standby >= 3 )) || fail "only $n_standby health sample(s) from the standby during the ${CUT_S} s cut"
rec_during=$(tail -n +$((lines + 1)) "$WORK/monitor.out" | grep -c '"type":"recovered","group_id":"gyro"' || true)
rec_mask=$(field "$(tail -n +$((lines + 1)) "$WORK/monitor.out" | grep '"type":"recovered","group_id":"gyro"' | tail -n 1)" channels_used_mask)
(( rec_during >= 100 )) || fail "only $rec_during estimates on h4 during the ${CUT_S} s cut (100 Hz)"
(( (rec_mask & 4) == 0 )) || fail "the standby's estimate uses the isolated channel_id 2 (mask $rec_mask)"
restore h2
log "h2 restored"

# ---- the primary back
lines=$(wc -l <"$WORK/monitor.out")
back=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro".*"from":"primary"' 15)
back_ms=$(( ($(field "$back" received_ns) - t_restore) / 1000000 ))
sleep 2
after=$(health_rows "$lines")
# The primary was cut off from the samples too: its own view of the group went STALE. What
# subscribers get from it once it is back is measured (and reported), its final state checked.
flaps=$(awk '$3 != "ISOLATED" || $4 != "[2]"' <<<"$after" | grep -c . || true)
last=$(tail -n 1 <<<"$after")
[ "$(awk '{print $2, $3, $4}' <<<"$last")" = "primary ISOLATED [2]" ] ||
  fail "2 s after the restore the group's health is not the primary's ISOLATED [2]: $last"
for p in sim primary standby monitor; do kill -0 "$(pid_of $p)" 2>/dev/null || fail "$p is gone"; done
stop sim
stop monitor
stop standby
[ "$STOP_STATUS" = 0 ] || fail "the standby exited with $STOP_STATUS"
stop primary
[ "$STOP_STATUS" = 0 ] || fail "the primary exited with $STOP_STATUS"
log "PASS: primary (h2) cut ${CUT_S} s: health from the standby (h3) on h4 $gap_ms ms after the primary's last, $n_standby health and $rec_during estimates during the cut, all ISOLATED [2]; primary owner again $back_ms ms after the restore, $flaps health sample(s) other than ISOLATED [2] after it"
