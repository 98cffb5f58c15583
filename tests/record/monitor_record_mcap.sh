#!/usr/bin/env bash
# fdi-monitor --record FILE.mcap, read by the official readers. GIVEN the service on the step
# demo's gyro group (aux_sensor) and the simulator stepping gyro sensor 2 by 0.1 deg/s at 2 s (4 s), a
# monitor with --json --record FILE.mcap --record-samples, and a second monitor recording too,
# WHEN the first is stopped with SIGINT and the second killed with SIGKILL, THEN
#  - the first file is whole: @mcap/core's stream reader (CRCs checked) and its indexed reader
#    (through the summary and the chunk index) read it, and Foxglove's OMG IDL deserializer
#    decodes every message with the schema stored in the file (tests/js/mcap_check.mjs);
#  - each channel fdi/<topic>/<group> holds as many messages as the same monitor printed lines
#    of that type and group with --json; the last gyro health isolates sensor 2 (channel_id 1);
#    the inputs are there (fdi/sample/gyro);
#  - the killed one's file is readable up to its last whole chunk (more than 0 messages, each
#    decoded), without its summary;
#  - replayed by fdi-sim --replay FILE --fast into a fresh service, the same channel is isolated
#    at the same epochs: the service's log names the same detection and isolation epochs.
# usage: monitor_record_mcap.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
CHECK="$REPO/tests/js/mcap_check.mjs"
if ! command -v node >/dev/null || [ ! -d "$REPO/tests/js/node_modules/@mcap/core" ]; then
  echo "SKIP: node or tests/js/node_modules missing (scripts/bootstrap.sh installs them)"
  exit 0
fi
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
step_scenario "$WORK/scenario.yaml" record 4 5 "$GROUP" 2 2.0   # sensor 2 (channel_id 1)
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --record "$WORK/run.mcap" --record-samples
start killed "$MONITOR" --domain "$DOMAIN" --record "$WORK/killed.mcap" --record-samples
wait_for "$WORK/monitor.out" '"type":"health"' 15
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 2 --quiet
wait_exit sim 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS"
sleep 0.5
stop killed KILL
stop monitor
[ "$STOP_STATUS" = 0 ] || fail "fdi-monitor exited with $STOP_STATUS: $(cat "$WORK/monitor.err")"
stop service
grep -q "recorded [0-9]* message(s) to $WORK/run.mcap" "$WORK/monitor.err" || fail "no 'recorded' line: $(cat "$WORK/monitor.err")"
node "$CHECK" "$WORK/run.mcap" >"$WORK/check.json" 2>"$WORK/check.err" || fail "the recording does not read: $(cat "$WORK/check.err")"
report=$(python3 - "$WORK/check.json" "$WORK/monitor.out" <<'PY'
import collections, json, sys
check = json.load(open(sys.argv[1]))
printed = collections.Counter()
for line in open(sys.argv[2]):
    if line.startswith("{"):
        o = json.loads(line)
        printed[f"fdi/{o['type']}/{o['group_id']}"] += 1
topics = check["topics"]
counts = {t: v["count"] for t, v in topics.items()}
problems = []
for t, n in sorted(printed.items()):
    if counts.get(t) != n:
        problems.append(f"{t}: {counts.get(t)} recorded, {n} printed")
for t in ("fdi/health/gyro", "fdi/recovered/gyro", "fdi/sample/gyro"):
    if counts.get(t, 0) == 0:
        problems.append(f"no messages on {t}")
last = topics.get("fdi/health/gyro", {}).get("last") or {}
if last.get("isolated_channel") != 1 or list(last.get("isolated_channels", [])) != [1]:
    problems.append(f"the last gyro health isolates {last.get('isolated_channels')}, not sensor 2 (channel_id 1)")
if topics.get("fdi/health/gyro", {}).get("schema") != "fdi::msg::Health":
    problems.append("fdi/health/gyro's schema is not fdi::msg::Health")
print("FAIL " + "; ".join(problems) if problems else
      f"{check['messages']} messages in {check['chunks']} chunks, " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())))
PY
)
[[ "$report" != FAIL* ]] || fail "$report"
node "$CHECK" "$WORK/killed.mcap" --truncated >"$WORK/killed.json" 2>"$WORK/killed.err" ||
  fail "the killed monitor's recording does not read up to its last chunk: $(cat "$WORK/killed.err")"
killed=$(python3 -c 'import json,sys; c=json.load(open(sys.argv[1])); print(c["messages"], c["complete"])' "$WORK/killed.json")
read -r killed_n killed_complete <<<"$killed"
(( killed_n > 0 )) || fail "nothing readable in the killed monitor's recording"
[ "$killed_complete" = False ] || fail "the killed monitor's recording has a footer: it was not killed mid-run?"
# the recording's samples into a fresh service: the same verdict at the same epochs
verdicts() {  # the service log's detection and isolation epochs, and the isolated sensor
  sed -n 's/.*group gyro: NOMINAL -> FAULT_DETECTED .*epoch \([0-9]*\)).*/detected \1/p; s/.*group gyro: FAULT_DETECTED -> ISOLATED (epoch \([0-9]*\)).*/isolated \1/p' "$1" | head -n 2 | tr '\n' ' '
  grep -o '"isolated_channels":\[[0-9,]*\]' "$2" | tail -n 1
}
live=$(verdicts "$WORK/service.err" "$WORK/monitor.out")
start service2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor2 "$MONITOR" --domain "$DOMAIN" --json
wait_for "$WORK/monitor2.out" '"type":"health"' 15
start replay "$SIM" --replay "$WORK/run.mcap" --domain "$DOMAIN" --wait-readers 1
wait_exit replay 30
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim --replay exited with $STOP_STATUS: $(tail -n 3 "$WORK/replay.err")"
sleep 0.5
stop monitor2
stop service2
replayed=$(verdicts "$WORK/service2.err" "$WORK/monitor2.out")
[[ "$live" == "detected "*" isolated "*'"isolated_channels":[1]' ]] || fail "the live run's verdict: '$live'"
[ "$replayed" = "$live" ] || fail "replayed: '$replayed', live: '$live'"
log "PASS: $report; after SIGKILL: $killed_n messages readable, every one decoded; replayed in real time into a fresh service: $replayed, as live"
