#!/usr/bin/env bash
# The live dashboard in a real browser (docs/dashboard.md): web_demo (the dashboard's server fed
# by a scripted fake monitor) and Debian's chromium headless driven by tests/js/dashboard_check.mjs.
#   1. the group's card shows "sensor 2 ISOLATED" within 2 s of the demo's isolation; no request
#      to any other host; no console error; GET /api/status agrees with the page;
#   2. the demo is stopped (SIGSTOP): the page shows STALE within 4 s;
#   3. the demo is killed (SIGKILL) and started again on the same port: the page shows
#      disconnected within 4 s, then is live again by itself;
#   4. the checker fails when it should: a channel that never isolates is not "seen".
# Usage: dashboard_in_chromium.sh BUILD_DIR SOURCE_DIR
# Skips (exit 0, "SKIP: ...") without node, tests/js/node_modules or /usr/bin/chromium.
# FDI_WEB_DEMO: the web_demo binary (default BUILD_DIR/bin/web_demo); FDI_DASHBOARD_SCREENSHOT:
# where to keep the screenshot (default: the temporary directory, removed at the end).
set -u
build=${1:?usage: dashboard_in_chromium.sh BUILD_DIR SOURCE_DIR}
src=${2:?usage: dashboard_in_chromium.sh BUILD_DIR SOURCE_DIR}
demo=${FDI_WEB_DEMO:-$build/bin/web_demo}
check=$src/tests/js/dashboard_check.mjs
command -v node >/dev/null 2>&1 || { echo "SKIP: node is not installed"; exit 0; }
[ -d "$src/tests/js/node_modules/puppeteer-core" ] || { echo "SKIP: $src/tests/js/node_modules (puppeteer-core) is missing: npm ci in tests/js"; exit 0; }
[ -x /usr/bin/chromium ] || { echo "SKIP: /usr/bin/chromium is missing"; exit 0; }
[ -x "$demo" ] || { echo "FAIL: no web_demo at $demo"; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/fdi-dashboard.XXXXXX")
demo_pid=""; check_pid=""
cleanup() {
  for p in $check_pid $demo_pid; do
    kill -CONT "$p" 2>/dev/null; kill "$p" 2>/dev/null
  done
  for p in $check_pid $demo_pid; do wait "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail=0
t_start=$(date +%s%N)

# start_demo LISTEN OUT: web_demo in the background, demo_pid set; waits for its "url:" line
start_demo() {
  # --from-first-client: the 2 s count from the page's connection (chromium may take longer
  # than that to start on a busy machine: the isolation is still seen live, not in a snapshot)
  "$demo" --listen "$1" --isolate-after-s 2 --duration-s 30 --from-first-client >"$2" 2>"$2.err" &
  demo_pid=$!
  for _ in $(seq 100); do
    grep -q '^url: ' "$2" 2>/dev/null && return 0
    kill -0 "$demo_pid" 2>/dev/null || break
    sleep 0.05
  done
  echo "FAIL: web_demo --listen $1 did not start:"; cat "$2" "$2.err"; exit 1
}

start_demo 127.0.0.1:0 "$work/demo1.out"
url=$(sed -n 's/^url: //p' "$work/demo1.out" | head -1)
port=${url##*:}; port=${port%/}
echo "web_demo at $url (pid $demo_pid)"
shot=${FDI_DASHBOARD_SCREENSHOT:-$work/dashboard.png}

node "$check" --url "$url" --group gyro --channel 2 --expect ISOLATED --timeout-s 15 --screenshot "$shot" \
  --phase-file "$work/phase" --stale-within-s 4 --relive-timeout-s 8 >"$work/check.json" 2>"$work/check.err" &
check_pid=$!
# the feed's outage, as the checker asks for it
phase=""
while kill -0 "$check_pid" 2>/dev/null; do
  now=$(cat "$work/phase" 2>/dev/null)
  if [ "$now" != "$phase" ]; then
    phase=$now
    case "$phase" in
      seen) kill -STOP "$demo_pid"; echo "demo stopped (SIGSTOP)";;
      stale)
        kill -KILL "$demo_pid"; wait "$demo_pid" 2>/dev/null; echo "demo killed (SIGKILL)"
        sleep 0.3  # the page sees the connection refused at least once
        start_demo "127.0.0.1:$port" "$work/demo2.out"; echo "demo restarted on port $port (pid $demo_pid)";;
    esac
  fi
  sleep 0.05
done
wait "$check_pid"; rc=$?; check_pid=""
cat "$work/check.json"; sed 's/^/check stderr: /' "$work/check.err"
isolated_ns=$(sed -n 's/^isolated_ns: //p' "$work/demo1.out" | head -1)

python3 - "$work/check.json" "${isolated_ns:-0}" "$rc" <<'PY' || fail=1
import json, sys
path, isolated_ns, rc = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
try:
    r = json.load(open(path))
except Exception as e:
    print(f"FAIL: the checker printed no JSON ({e})"); sys.exit(1)
bad = 0
def check(ok, what):
    global bad
    print(("ok   " if ok else "FAIL ") + what)
    bad |= not ok
check(isolated_ns > 0, "web_demo printed isolated_ns")
seen = int(r["seen_ns"]) if r.get("seen_ns") else 0
check(seen > 0, "the page showed sensor 2 ISOLATED")
if seen and isolated_ns:
    check(seen - isolated_ns <= 2_000_000_000, f"seen {(seen - isolated_ns) / 1e6:.0f} ms after the isolation (<= 2000 ms)")
check(r.get("other_hosts") == [], f"no request to another host {r.get('other_hosts')}")
check(r.get("console_errors") == [], f"no console error {r.get('console_errors')}")
check(r.get("status_agrees") is True, "GET /api/status agrees with the page")
check(r.get("stale_after_ms") is not None and r["stale_after_ms"] <= 4000,
      f"stale {r.get('stale_after_ms')} ms after the feed stopped (<= 4000 ms): {r.get('stale_text')!r}")
check(r.get("disconnected_after_ms") is not None and r["disconnected_after_ms"] <= 4000,
      f"disconnected {r.get('disconnected_after_ms')} ms after the feed was killed (<= 4000 ms)")
check(r.get("reconnected_after_ms") is not None, f"live again by itself {r.get('reconnected_after_ms')} ms later "
      f"({r.get('connections')} connections)")
check(r.get("ok") is True and rc == 0, f"the checker's verdict (exit {rc}) {r.get('failures', '')}")
sys.exit(1 if bad else 0)
PY

# the checker fails when it should: sensor 4 never isolates (the restarted demo isolates sensor 2)
node "$check" --url "$url" --group gyro --channel 4 --expect ISOLATED --timeout-s 3 >"$work/neg.json" 2>&1
neg=$?
if [ "$neg" -eq 1 ] && grep -q '"seen_ns":null' "$work/neg.json"; then
  echo "ok   the checker fails for a channel that never isolates (exit 1)"
else
  echo "FAIL the checker did not fail for sensor 4 (exit $neg):"; cat "$work/neg.json"; fail=1
fi

echo "took $(( ($(date +%s%N) - t_start) / 1000000 )) ms; screenshot: $shot"
[ "$fail" -eq 0 ] && echo "PASS" || echo "FAIL"
exit "$fail"
