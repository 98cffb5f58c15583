#!/usr/bin/env bash
# GIVEN fdi-sim on h1, fdi-service on h2 and fdi-monitor on h3 (multicast discovery, UDPv4
# only), the group NOMINAL, WHEN h1's link is cut for 3 s, THEN the service's group goes STALE
# within the deadline plus slack, with the deadline-missed reason, the monitor on h3 keeps
# receiving health (the heartbeat) and the group stays STALE until the link is back (no sample
# passes a cut link: shared memory would carry them), nothing crashes; WHEN the link is restored,
# THEN the group is NOMINAL again (the simulator never stopped).
# usage: link_cut.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
source "$(dirname "$0")/netns.sh"
netns_require
make_hosts 3
GROUP="$CONFIGS/groups/aux_sensor.yaml"
DEADLINE_MS=200
CUT_S=3
service_config "$WORK/service.yaml" "$GROUP" 500 "$DEADLINE_MS"
steady_scenario "$WORK/scenario.yaml" multihost-cut 30 9 "$GROUP"
start_on service h2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start_on monitor h3 "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start_on sim h1 "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"NOMINAL"' 15
no_domain_shm
sleep 1
lines=$(wc -l <"$WORK/monitor.out")
t_cut=$(date +%s%N)
cut h1
log "h1 (fdi-sim) cut"
stale=$(wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"STALE".*"reason_mask":2,' 3)
stale_ms=$(( ($(field "$stale" received_ns) - t_cut) / 1000000 ))
(( stale_ms <= DEADLINE_MS + 500 )) || fail "STALE with the deadline-missed reason $stale_ms ms after the cut (deadline $DEADLINE_MS ms)"
while (( ($(date +%s%N) - t_cut) / 1000000 < CUT_S * 1000 )); do sleep 0.05; done
t_restore=$(date +%s%N)
during=$(tail -n +$((lines + 1)) "$WORK/monitor.out" | grep '"type":"health","group_id":"gyro"' || true)
restore h1
log "h1 restored"
# every health sample during the cut, after the first STALE one, is STALE: nothing got through
after_stale=$(sed -n '/"state":"STALE"/,$p' <<<"$during")
n_during=$(grep -c . <<<"$after_stale" || true)
grep -v '"state":"STALE"' <<<"$after_stale" | grep -q . &&
  fail "health other than STALE during the cut (samples passed a cut link): $(grep -v '"state":"STALE"' <<<"$after_stale" | tail -n 1)"
(( n_during >= 3 )) || fail "only $n_during STALE health sample(s) on h3 during the ${CUT_S} s cut (heartbeat 500 ms)"
lines=$(wc -l <"$WORK/monitor.out")
back=$(wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"NOMINAL"' 10)
back_ms=$(( ($(field "$back" received_ns) - t_restore) / 1000000 ))
for p in sim service monitor; do kill -0 "$(pid_of $p)" 2>/dev/null || fail "$p is gone after the cut"; done
stop sim
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
stop monitor
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: h1 cut ${CUT_S} s: STALE (deadline missed) $stale_ms ms after the cut, $n_during STALE health samples received on h3 during it, NOMINAL again $back_ms ms after the restore"
