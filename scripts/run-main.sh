#!/usr/bin/env bash
# The main job, the live demo: install what is missing, build, then start the FDI service
# (configs/service.yaml), a monitor, and the simulator with the step-fault scenario
# (configs/scenarios/step_fault_demo.yaml) on a private DDS domain. Gyro sensor 2 steps by
# 0.1 deg/s at t = 8 s: the monitor shows the fault detected, sensor 2 isolated and the
# recovered estimate continuing; then everything stops cleanly and the demo checks itself.
# The JSON monitor also serves the live dashboard (its URL is printed; docs/dashboard.md) and
# records everything, inputs included, to build/demo/demo.mcap (Foxglove Studio opens it).
#   FDI_DEMO_DOMAIN=N  DDS domain id (default 42)
#   FDI_DEMO_WEB=ADDR:PORT  the dashboard's address (default 127.0.0.1:8080; a free port if
#                      that one is taken)
#   FDI_DEMO_HOLD_S=S  keep the dashboard up S seconds after the demo (default 0)
#   --secure           the same demo with DDS Security (docs/security.md): a fresh PKI in
#                      build/demo/pki (scripts/make-pki.sh), each process with its role's files,
#                      and an unsecured monitor that must receive nothing
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
secure=0
for arg in "$@"; do
  case "$arg" in
    --secure) secure=1 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "run-main: unknown argument '$arg' (usage: bash scripts/run-main.sh [--secure])" >&2; exit 2 ;;
  esac
done
"$root/scripts/bootstrap.sh"
build="$root/build/release"
echo "run-main: configuring and building the service, simulator and monitor in build/release (a few minutes the first time)..." >&2
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFDI_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target fdi-service fdi-sim fdi-monitor >/dev/null
domain=${FDI_DEMO_DOMAIN:-42}
out="$root/build/demo"
mkdir -p "$out"
rm -f "$out"/*.log "$out"/*.jsonl
sec_service=() sec_sim=() sec_monitor=()
if [ "$secure" = 1 ]; then
  bash "$root/scripts/make-pki.sh" "$out/pki" --domain "$domain" --in-repo --force 2>/dev/null
  sec_service=(--security "$out/pki/service.yaml") sec_sim=(--security "$out/pki/sensor.yaml")
  sec_monitor=(--security "$out/pki/monitor.yaml")
  echo "run-main: secured (DDS Security; PKI in build/demo/pki, docs/security.md)" >&2
fi
declare -a pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  sleep 0.3
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT
stop() {  # stop PID: SIGINT, wait; the exit status goes to $status
  status=0
  kill -INT "$1" 2>/dev/null || true
  wait "$1" 2>/dev/null || status=$?
}

echo "run-main: domain $domain; logs in build/demo/" >&2
"$build/bin/fdi-service" --domain "$domain" "${sec_service[@]}" 2>"$out/service.log" &
svc=$!
pids+=("$svc")
# the JSON monitor serves the dashboard and records the run (a free port if the default is taken)
web=${FDI_DEMO_WEB:-127.0.0.1:8080}
# (secured, the monitor role reads no samples: docs/security.md)
samples=(--record-samples) sample_readers=2
[ "$secure" = 0 ] || samples=() sample_readers=1
start_json_monitor() {
  "$build/bin/fdi-monitor" --domain "$domain" "${sec_monitor[@]}" --json --web "$1" --record "$out/demo.mcap" "${samples[@]}" \
    >"$out/monitor.jsonl" 2>"$out/monitor.log" &
  json=$!
}
rm -f "$out/demo.mcap"
start_json_monitor "$web"
url=""
for _ in $(seq 50); do
  url=$(sed -n 's/^fdi-monitor: dashboard at \(.*\)$/\1/p' "$out/monitor.log")
  [ -n "$url" ] && break
  if ! kill -0 "$json" 2>/dev/null; then  # it could not listen there: any free port
    wait "$json" 2>/dev/null || true
    echo "run-main: $(tail -n 1 "$out/monitor.log"); the dashboard takes a free port instead" >&2
    start_json_monitor "${web%:*}:0"
  fi
  sleep 0.1
done
pids+=("$json")
echo "run-main: dashboard: ${url:-(not started: build/demo/monitor.log)}  (live while the demo runs)" >&2
"$build/bin/fdi-monitor" --domain "$domain" "${sec_monitor[@]}" &
mon=$!
pids+=("$mon")
if [ "$secure" = 1 ]; then  # no credentials: must receive nothing
  "$build/bin/fdi-monitor" --domain "$domain" --json >"$out/unsecured_monitor.jsonl" 2>&1 &
  plain=$!
  pids+=("$plain")
fi
# (two readers of fdi/sample unless secured: the service's and the recording monitor's)
"$build/bin/fdi-sim" --domain "$domain" "${sec_sim[@]}" --wait-readers "$sample_readers" --quiet 2>"$out/sim.log" || {
  echo "run-main: the simulator failed:" >&2
  cat "$out/sim.log" >&2
  exit 1
}
sleep 1
hold=${FDI_DEMO_HOLD_S:-0}
if [ "$hold" != 0 ]; then
  echo "run-main: the dashboard stays up for $hold s: $url" >&2
  sleep "$hold"
fi
stop "$mon"
mon_status=$status
stop "$json"
json_status=$status
stop "$svc"
svc_status=$status
[ "$secure" = 1 ] && stop "$plain"
pids=()

echo
echo "== service log: state changes"
grep -E "NOMINAL|FAULT_DETECTED|ISOLATED|isolated sensor|stopped" "$out/service.log" | grep -v ": channel_id" || true
# (FAULT_DETECTED lasts a few epochs; the health topic keeps the current state, so the service
# log, one line per change, is where it is certain to be)
detected=$(grep -c 'group gyro: NOMINAL -> FAULT_DETECTED' "$out/service.log" || true)
iso=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$out/monitor.jsonl" || true)
after=$(grep '"type":"recovered","group_id":"gyro"' "$out/monitor.jsonl" | grep '"state":"ISOLATED"' | grep -c '"channels_used_mask":13,' || true)
accel=$(grep '"type":"recovered","group_id":"accel"' "$out/monitor.jsonl" | grep -c '"state":"NOMINAL"' || true)
ok=1
[ "$detected" -ge 1 ] || { echo "demo: the fault was not detected" >&2; ok=0; }
grep -q '"isolated_channel":1,' <<<"$iso" || { echo "demo: sensor 2 was not isolated" >&2; ok=0; }
[ "$after" -ge 100 ] || { echo "demo: only $after recovered gyro estimates after the isolation" >&2; ok=0; }
[ "$svc_status" = 0 ] && [ "$mon_status" = 0 ] && [ "$json_status" = 0 ] ||
  { echo "demo: unclean exit (service $svc_status, monitors $mon_status/$json_status)" >&2; ok=0; }
if [ "$secure" = 1 ]; then
  leaked=$(grep -c '"type"' "$out/unsecured_monitor.jsonl" || true)
  [ "$leaked" = 0 ] || { echo "demo: the unsecured monitor received $leaked messages" >&2; ok=0; }
fi
if [ "$ok" = 1 ]; then
  delay=$(sed -n 's/.*"isolation_delay_s":\([^,]*\),.*/\1/p' <<<"$iso")
  echo "demo: PASS - fault detected, gyro sensor 2 isolated ${delay} s after detection, $after recovered gyro"
  echo "      estimates published after it from sensors 1, 3, 4; $accel accelerometer estimates NOMINAL;"
  echo "      service, monitor and simulator stopped cleanly."
  [ "$secure" = 0 ] || echo "      Secured (DDS Security): an unsecured monitor on the same domain received nothing."
  echo "      Recorded: build/demo/demo.mcap ($(sed -n 's/^fdi-monitor: recorded \([0-9]*\) message.*/\1/p' "$out/monitor.log") messages; Foxglove Studio opens it)."
else
  echo "demo: FAIL (logs in build/demo/)" >&2
  exit 1
fi
