#!/usr/bin/env bash
# The dashboard on the real pipeline. GIVEN the service on the step demo's gyro group
# (aux_sensor), fdi-monitor --web 127.0.0.1:0 --json, and Debian's chromium headless on the URL
# the monitor printed (tests/js/dashboard_check.mjs, puppeteer-core), WHEN the simulator steps
# gyro sensor 2 by 0.1 deg/s at 3 s, THEN the page shows "sensor 2 ISOLATED" within 2 s of the
# service's isolation (the first ISOLATED health's timestamp_ns, as the same monitor printed it
# with --json), with no request to another host, no console error, and GET /api/status agreeing.
# usage: dashboard_step_demo.sh BUILD_DIR CONFIG_DIR DOMAIN SOURCE_DIR
# FDI_DASHBOARD_SCREENSHOT=FILE keeps the screenshot (docs/dashboard.png is one).
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
REPO=$4
CHECK="$REPO/tests/js/dashboard_check.mjs"
if ! command -v node >/dev/null || [ ! -d "$REPO/tests/js/node_modules/puppeteer-core" ] || [ ! -x /usr/bin/chromium ]; then
  echo "SKIP: node, tests/js/node_modules or /usr/bin/chromium missing (scripts/bootstrap.sh installs them)"
  exit 0
fi
GROUP="$CONFIGS/groups/aux_sensor.yaml"
service_config "$WORK/service.yaml" "$GROUP"
step_scenario "$WORK/scenario.yaml" dashboard 6 5 "$GROUP" 2 3.0   # sensor 2 (channel_id 1)
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
start monitor "$MONITOR" --domain "$DOMAIN" --json --web 127.0.0.1:0
wait_for "$WORK/monitor.err" 'dashboard at http://' 10
url=$(sed -n 's/^fdi-monitor: dashboard at \(.*\)$/\1/p' "$WORK/monitor.err")
start browser node "$CHECK" --url "$url" --group gyro --channel 2 --expect ISOLATED --timeout-s 30 --screenshot "$WORK/dashboard.png"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
wait_exit browser 45
browser_status=$STOP_STATUS
wait_exit sim 30
stop monitor
stop service
[ "$browser_status" = 0 ] || fail "the browser check failed ($browser_status): $(cat "$WORK/browser.out" "$WORK/browser.err" | tail -c 1500)"
iso_ns=$(grep -m1 '"type":"health","group_id":"gyro","state":"ISOLATED"' "$WORK/monitor.out" | sed -n 's/.*"timestamp_ns":\([0-9]*\),.*/\1/p')
[ -n "$iso_ns" ] || fail "the monitor printed no ISOLATED health"
report=$(python3 - "$WORK/browser.out" "$iso_ns" <<'PY'
import json, sys
r = json.loads(open(sys.argv[1]).read().strip().splitlines()[-1])
lag_ms = (int(r["seen_ns"]) - int(sys.argv[2])) / 1e6
bad = []
if not (0 <= lag_ms <= 2000): bad.append(f"seen {lag_ms:.0f} ms after the service's isolation (2 s at most)")
if r.get("other_hosts"): bad.append(f"requests to other hosts: {r['other_hosts']}")
if r.get("console_errors"): bad.append(f"console errors: {r['console_errors']}")
if r.get("status_agrees") is not True: bad.append("GET /api/status does not agree with the page")
print("FAIL " + "; ".join(bad) if bad else f"sensor 2 ISOLATED on the page {lag_ms:.0f} ms after the service's isolation")
PY
)
[[ "$report" != FAIL* ]] || fail "$report"
[ -z "${FDI_DASHBOARD_SCREENSHOT:-}" ] || cp "$WORK/dashboard.png" "$FDI_DASHBOARD_SCREENSHOT"
log "PASS: $report; no request to another host, no console error, /api/status agrees"
