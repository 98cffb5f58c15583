#!/usr/bin/env bash
# GIVEN a service, a simulator and a monitor on one domain (every participant announces the
# services' 1 s lease), WHEN the simulator is stopped (SIGSTOP) for 2.5 s, longer than its lease,
# and continued, THEN it says it left the domain and joined again with a new participant, and
# the group is NOMINAL again at the monitor within 5 s (its samples reach the service again);
# WHEN the monitor is stopped for 2.5 s and continued, THEN it joins again the same way and
# prints health again within 5 s. Without the rejoin, the stopped side keeps peers that have
# dropped it, and Fast DDS 2.9.1 now and then never matches such a pair again.
# usage: stall_rejoin.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
GROUP="$CONFIGS/groups/five_main.yaml"
STALL_S=2.5
service_config "$WORK/service.yaml" "$GROUP" 500
steady_scenario "$WORK/scenario.yaml" stall-rejoin 60 7 "$GROUP"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every 1000
wait_for "$WORK/monitor.out" '"type":"health","group_id":"gyro"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_for "$WORK/monitor.out" '"group_id":"gyro","state":"NOMINAL"' 15

# the simulator: stopped longer than its lease, the group goes STALE, then NOMINAL again
t_stop=$(date +%s%N)
kill -STOP "$(pid_of sim)"
sleep "$STALL_S"
lines=$(wc -l <"$WORK/monitor.out")
kill -CONT "$(pid_of sim)"
t_cont=$(date +%s%N)
wait_for "$WORK/sim.err" 'did not run for [0-9]+ ms, longer than its participant lease \(1000 ms\).*joining again with a new participant' 5
wait_for "$WORK/sim.err" 'joined domain [0-9]+ again' 5
# a STALE health received while the simulator was stopped (by its received_ns: the monitor may
# print a line a moment after it received it, and the group may have been STALE already)
awk -v a="$t_stop" -v b="$t_cont" '/"type":"health","group_id":"gyro","state":"STALE"/ {
    if (match($0, /"received_ns":[0-9]+/)) { t = substr($0, RSTART + 14, RLENGTH - 14) + 0; if (t >= a && t <= b) found = 1 } }
  END { exit !found }' "$WORK/monitor.out" ||
  fail "the group never went STALE while the simulator was stopped"
back=$(wait_for_after "$WORK/monitor.out" "$lines" '"group_id":"gyro","state":"NOMINAL"' 5)
sim_ms=$(( ($(field "$back" received_ns) - t_cont) / 1000000 ))
log "simulator stopped ${STALL_S} s: joined again; the group NOMINAL ${sim_ms} ms after SIGCONT"

# the monitor: stopped longer than its lease, joins again and prints health again
kill -STOP "$(pid_of monitor)"
sleep "$STALL_S"
kill -CONT "$(pid_of monitor)"
t_cont=$(date +%s%N)
wait_for "$WORK/monitor.err" 'did not run for [0-9]+ ms, longer than its participant lease \(1000 ms\).*joining again with a new participant' 5
lines=$(wc -l <"$WORK/monitor.out")
hit=$(wait_for_after "$WORK/monitor.out" "$lines" '"type":"health","group_id":"gyro","state":"NOMINAL"' 5)
mon_ms=$(( ($(field "$hit" received_ns) - t_cont) / 1000000 ))
log "monitor stopped ${STALL_S} s: joined again; health ${mon_ms} ms after SIGCONT"

stop sim
stop monitor
[ "$STOP_STATUS" = 0 ] || fail "fdi-monitor exited with $STOP_STATUS"
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS"
log "PASS: a simulator and a monitor stopped ${STALL_S} s each joined again with new participants; NOMINAL ${sim_ms} ms and health ${mon_ms} ms after SIGCONT"
