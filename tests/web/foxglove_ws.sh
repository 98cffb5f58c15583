#!/usr/bin/env bash
# The Foxglove WebSocket server (monitor/foxglove_server.hpp, fdi-monitor --foxglove) read by
# Foxglove's own client: foxglove_demo (the server fed with real Health / Recovered samples,
# channel 1 isolated after 2 s) and tests/js/foxglove_check.mjs (FoxgloveClient of
# @foxglove/ws-protocol over ws, Foxglove's OMG IDL decoder):
#   1. subprotocol foxglove.websocket.v1 selected; fdi/health/gyro advertised (cdr, omgidl,
#      fdi::msg::Health) and fdi/recovered/gyro too (added after the client connected); every
#      message decodes; ISOLATED with isolated_channel 1 seen within 2 s of the demo's isolation;
#   2. a WebSocket client offering no subprotocol, or another one, is refused (HTTP 400), a plain
#      HTTP GET gets 426;
#   3. a client killed (SIGKILL) mid-stream: the demo keeps running; a client that reads nothing
#      (SIGSTOP) while the demo publishes a burst (SIGUSR1): publishing never waits on it, its
#      oldest messages are dropped and counted; then a second client works;
#   4. the checker fails when it should: channel 4 never isolates (exit 1, seen_ns null);
#   5. the demo ends by itself at --duration-s, exit 0.
# Usage: foxglove_ws.sh BUILD_DIR SOURCE_DIR
# Skips (exit 0, "SKIP: ...") without node or tests/js/node_modules.
# FDI_FOXGLOVE_DEMO: the foxglove_demo binary (default BUILD_DIR/bin/foxglove_demo).
set -u
build=${1:?usage: foxglove_ws.sh BUILD_DIR SOURCE_DIR}
src=${2:?usage: foxglove_ws.sh BUILD_DIR SOURCE_DIR}
demo=${FDI_FOXGLOVE_DEMO:-$build/bin/foxglove_demo}
js=$src/tests/js
check=$js/foxglove_check.mjs
command -v node >/dev/null 2>&1 || { echo "SKIP: node is not installed"; exit 0; }
[ -d "$js/node_modules" ] || { echo "SKIP: $js/node_modules is missing: npm ci in tests/js"; exit 0; }
for m in @foxglove/ws-protocol ws @foxglove/omgidl-parser @foxglove/omgidl-serialization; do
  [ -d "$js/node_modules/$m" ] || { echo "FAIL: $js/node_modules/$m is missing (npm ci in tests/js)"; exit 1; }
done
[ -x "$demo" ] || { echo "FAIL: no foxglove_demo at $demo"; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/fdi-foxglove.XXXXXX")
demo_pid=""; client_pid=""
cleanup() {
  for p in $client_pid $demo_pid; do kill -CONT "$p" 2>/dev/null; kill "$p" 2>/dev/null; done
  for p in $client_pid $demo_pid; do wait "$p" 2>/dev/null; done
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail=0
t_start=$(date +%s%N)
ok()   { echo "ok   $*"; }
bad()  { echo "FAIL $*"; fail=1; }
demo_alive() { kill -0 "$demo_pid" 2>/dev/null; }

"$demo" --listen 127.0.0.1:0 --isolate-after-s 2 --duration-s 15 >"$work/demo.out" 2>"$work/demo.err" &
demo_pid=$!
for _ in $(seq 100); do
  grep -q '^url: ' "$work/demo.out" 2>/dev/null && break
  demo_alive || break
  sleep 0.05
done
url=$(sed -n '1s/^url: //p' "$work/demo.out")
[ -n "$url" ] || { echo "FAIL: foxglove_demo did not start (its first line is not 'url: ...'):"; cat "$work/demo.out" "$work/demo.err"; exit 1; }
echo "foxglove_demo at $url (pid $demo_pid)"

# --- 1. the official client sees the isolation live ----------------------------------------
node "$check" --url "$url" --topic fdi/health/gyro --schema-name fdi::msg::Health --isolated-channel 1 \
  --timeout-s 10 >"$work/check1.json" 2>"$work/check1.err"
rc=$?
cat "$work/check1.json"; sed 's/^/check stderr: /' "$work/check1.err"
isolated_ns=$(sed -n 's/^isolated_ns: //p' "$work/demo.out" | head -1)
added_ns=$(sed -n 's/^channel_added_ns: \([0-9]*\) .*/\1/p' "$work/demo.out" | head -1)
python3 - "$work/check1.json" "${isolated_ns:-0}" "$rc" "${added_ns:-0}" <<'PY' || fail=1
import json, sys
path, isolated_ns, rc, added_ns = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
try:
    r = json.load(open(path))
except Exception as e:
    print(f"FAIL the checker printed no JSON ({e})"); sys.exit(1)
bad = 0
def check(ok, what):
    global bad
    print(("ok   " if ok else "FAIL ") + what)
    bad |= not ok
check(rc == 0 and r.get("ok") is True, f"the checker's verdict (exit {rc}) {r.get('failures')}")
check(r.get("protocol") == "foxglove.websocket.v1", f"subprotocol selected: {r.get('protocol')!r}")
server = r.get("server") or {}
check(server.get("name") == "foxglove_demo" and server.get("capabilities") == [] and
      server.get("supportedEncodings") == ["cdr"] and bool(server.get("sessionId")), f"serverInfo {server}")
check(sorted(r.get("channels", [])) == ["fdi/health/gyro", "fdi/recovered/gyro"], f"channels advertised {r.get('channels')}")
batches = r.get("advertise_batches", [])
info_ns = int(r.get("server_info_ns") or 0)
if info_ns and added_ns and info_ns < added_ns:
    # connected before the channel was added: it must come in an advertise of its own, later
    check(batches == [["fdi/health/gyro"], ["fdi/recovered/gyro"]], f"a channel added later advertised live {batches}")
else:
    print(f"note the client connected after fdi/recovered/gyro was added: live advertising not exercised {batches}")
per = r.get("per_topic", {})
check(per.get("fdi/health/gyro", 0) >= 2 and per.get("fdi/recovered/gyro", 0) >= 1, f"messages decoded per topic {per}")
check(isolated_ns > 0, "foxglove_demo printed isolated_ns")
seen = int(r["seen_ns"]) if r.get("seen_ns") else 0
check(seen > 0, "ISOLATED with isolated_channel 1 decoded")
if seen and isolated_ns:
    check(seen - isolated_ns <= 2_000_000_000, f"seen {(seen - isolated_ns) / 1e6:.0f} ms after the isolation (<= 2000 ms)")
last = r.get("last") or {}
check(last.get("group_id") == "gyro" and last.get("isolated_channels") == [1] and len(last.get("channels", [])) == 5
      and last["channels"][1].get("state") == 2, f"the last Health decoded whole (group, isolated_channels, channels)")
sys.exit(1 if bad else 0)
PY

# --- 2. no subprotocol / another one / plain HTTP: refused -----------------------------------
(cd "$js" && node --input-type=module -e '
import WebSocket from "ws";
import http from "node:http";
const url = process.argv[1];
const attempt = (protocols) => new Promise((resolve) => {
  const ws = protocols ? new WebSocket(url, protocols) : new WebSocket(url);
  ws.on("unexpected-response", (_req, res) => { resolve(`http ${res.statusCode}`); ws.terminate(); });
  ws.on("open", () => { resolve(`open ${ws.protocol}`); ws.close(); });
  ws.on("error", (e) => resolve(`error ${e.message}`));
});
const plain = () => new Promise((resolve) => {
  http.get(url.replace(/^ws:/, "http:"), (res) => { res.resume(); resolve(`http ${res.statusCode}`); })
    .on("error", (e) => resolve(`error ${e.message}`));
});
console.log(`none: ${await attempt(null)}`);
console.log(`other: ${await attempt(["other.protocol.v1"])}`);
console.log(`plain: ${await plain()}`);
console.log(`both: ${await attempt(["other.protocol.v1", "foxglove.websocket.v1"])}`);
' "$url") >"$work/refuse.out" 2>&1
sed 's/^/  /' "$work/refuse.out"
grep -qx 'none: http 400' "$work/refuse.out" && ok "a client offering no subprotocol is refused (400)" ||
  bad "a client offering no subprotocol was not refused"
grep -qx 'other: http 400' "$work/refuse.out" && ok "a client offering another subprotocol is refused (400)" ||
  bad "a client offering another subprotocol was not refused"
grep -qx 'plain: http 426' "$work/refuse.out" && ok "a plain HTTP GET gets 426 Upgrade Required" ||
  bad "a plain HTTP GET did not get 426"
grep -qx 'both: open foxglove.websocket.v1' "$work/refuse.out" && ok "ours selected among several offered" ||
  bad "foxglove.websocket.v1 not selected among several offered"

# --- 3. a client killed mid-stream; the next one works --------------------------------------
node "$check" --url "$url" --isolated-channel 4 --timeout-s 30 --progress >"$work/killed.json" 2>"$work/killed.err" &
client_pid=$!
for _ in $(seq 100); do
  grep -q '^message 5$' "$work/killed.err" 2>/dev/null && break
  kill -0 "$client_pid" 2>/dev/null || break
  sleep 0.05
done
if grep -q '^message 5$' "$work/killed.err"; then
  kill -KILL "$client_pid"; wait "$client_pid" 2>/dev/null; client_pid=""
  ok "a client streaming (5 messages decoded) killed with SIGKILL"
else
  bad "the client to kill did not stream:"; cat "$work/killed.json" "$work/killed.err"
fi
sleep 0.5
demo_alive && ok "foxglove_demo still running after the client was killed" || bad "foxglove_demo died with its client"

# a client that reads nothing (SIGSTOP) during a burst (SIGUSR1: 50000 messages at once): the
# demo never waits on it (its oldest messages are dropped, counted), then it is killed
node "$check" --url "$url" --isolated-channel 4 --timeout-s 60 --progress >"$work/stalled.json" 2>"$work/stalled.err" &
client_pid=$!
for _ in $(seq 100); do
  grep -q '^message 3$' "$work/stalled.err" 2>/dev/null && break
  kill -0 "$client_pid" 2>/dev/null || break
  sleep 0.05
done
kill -STOP "$client_pid"
kill -USR1 "$demo_pid"
t_burst=$(date +%s%N)
for _ in $(seq 100); do
  grep -q '^burst: ' "$work/demo.out" && break
  sleep 0.05
done
burst_ms=$(( ($(date +%s%N) - t_burst) / 1000000 ))
grep -q '^burst: ' "$work/demo.out" && ok "a burst of 50000 messages published in ${burst_ms} ms with a client reading nothing" ||
  bad "no burst within 5 s of SIGUSR1 (publish blocked on a stalled client?)"
sleep 0.5
kill -KILL "$client_pid"; wait "$client_pid" 2>/dev/null; client_pid=""
sleep 0.3
demo_alive && ok "foxglove_demo still running after the stalled client was killed" || bad "foxglove_demo died with the stalled client"
node "$check" --url "$url" --isolated-channel 1 --timeout-s 10 >"$work/check2.json" 2>&1
rc=$?
if [ "$rc" -eq 0 ] && grep -q '"ok":true' "$work/check2.json"; then
  ok "a second client then sees ISOLATED channel 1"
else
  bad "the second client failed (exit $rc):"; cat "$work/check2.json"
fi

# --- 4. the checker fails when it should ----------------------------------------------------
node "$check" --url "$url" --isolated-channel 4 --timeout-s 2 >"$work/neg.json" 2>&1
neg=$?
if [ "$neg" -eq 1 ] && grep -q '"seen_ns":null' "$work/neg.json" && grep -q 'timeout after 2 s' "$work/neg.json"; then
  ok "the checker fails for a channel that never isolates (exit 1, timeout)"
else
  bad "the checker did not fail for channel 4 (exit $neg):"; cat "$work/neg.json"
fi

# --- 5. the demo ends by itself ----------------------------------------------------------------
demo_alive || bad "foxglove_demo ended early"
wait "$demo_pid"; drc=$?; demo_pid=""
published=$(sed -n 's/^published: //p' "$work/demo.out"); dropped=$(sed -n 's/^dropped: //p' "$work/demo.out")
[ "$drc" -eq 0 ] && ok "foxglove_demo ended at --duration-s with exit 0 ($published published)" ||
  { bad "foxglove_demo exit $drc:"; sed 's/^/  /' "$work/demo.err"; }
[ "${dropped:-0}" -gt 0 ] && ok "the stalled client's oldest messages dropped and counted ($dropped)" ||
  bad "no message counted dropped for the stalled client (dropped: ${dropped:-none})"

echo "took $(( ($(date +%s%N) - t_start) / 1000000 )) ms"
[ "$fail" -eq 0 ] && echo "PASS" || echo "FAIL"
exit "$fail"
