#!/usr/bin/env bash
# fdi-service speaks systemd's notify protocol: GIVEN NOTIFY_SOCKET (a unix datagram socket
# this test listens on) and WATCHDOG_USEC=1 s, THEN READY=1 arrives after start, WATCHDOG=1
# keeps arriving (every ~0.5 s, fed by the worker loop) and STOPPING=1 on SIGTERM. WHEN the
# worker loop stalls (test hook FDI_TEST_HANG_WORKER_AFTER_MS), THEN WATCHDOG=1 stops while
# the process lives, which is what makes systemd restart a hung service.
# usage: systemd_notify.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/lib.sh" "$1" "$2" "$3"
PYTHON=/usr/bin/python3   # Debian's, not a user's shim
[ -x "$PYTHON" ] || fail "needs $PYTHON (Debian's python3)"
service_config "$WORK/service.yaml" "$CONFIGS/groups/four_main.yaml"

# listen SOCKET LOG: records every notify line as "<monotonic s> <line>"; ends by itself
# after STOPPING=1 or 60 s
listen() {
  "$PYTHON" - "$1" "$2" <<'PY'
import socket, sys, time
s = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
s.bind(sys.argv[1])
s.settimeout(0.5)
end = time.monotonic() + 60
with open(sys.argv[2], "a", buffering=1) as log:
    log.write("%.3f LISTENING\n" % time.monotonic())
    while time.monotonic() < end:
        try:
            msg = s.recv(4096).decode("utf-8", "replace")
        except socket.timeout:
            continue
        for line in msg.split("\n"):
            if line:
                log.write("%.3f %s\n" % (time.monotonic(), line))
        if "STOPPING=1" in msg.split("\n"):
            break
PY
}
now_s() { "$PYTHON" -c 'import time; print("%.3f" % time.monotonic())'; }
# count_after LOG T LINE: lines equal to LINE logged after monotonic time T
count_after() { awk -v t="$2" -v l="$3" '$1 > t && $2 == l' "$1" | wc -l; }

# 1. a healthy service: READY, a steady watchdog, STOPPING on SIGTERM
SOCK=$WORK/notify.sock
start listener listen "$SOCK" "$WORK/notify.log"
wait_for "$WORK/notify.log" LISTENING 10
NOTIFY_SOCKET=$SOCK WATCHDOG_USEC=1000000 start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/notify.log" "READY=1" 20
grep -q "systemd watchdog: fed every 500 ms" "$WORK/service.err" || fail "the service did not see the 1 s watchdog"
t_ready=$(awk '$2 == "READY=1" {print $1; exit}' "$WORK/notify.log")
sleep 3
n=$(count_after "$WORK/notify.log" "$t_ready" WATCHDOG=1)
[ "$n" -ge 4 ] && [ "$n" -le 8 ] || fail "expected 4-8 WATCHDOG=1 in the 3 s after READY=1 (every 0.5 s), got $n"
stop service TERM
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS on SIGTERM"
wait_for "$WORK/notify.log" "STOPPING=1" 5
wait_exit listener 5
log "healthy: READY=1, $n WATCHDOG=1 in 3 s, STOPPING=1 on SIGTERM"

# 2. a worker loop that hangs 2 s after start: the watchdog goes silent, the process lives
SOCK2=$WORK/notify2.sock
start listener2 listen "$SOCK2" "$WORK/notify2.log"
wait_for "$WORK/notify2.log" LISTENING 10
NOTIFY_SOCKET=$SOCK2 WATCHDOG_USEC=1000000 FDI_TEST_HANG_WORKER_AFTER_MS=2000 \
  start service2 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/notify2.log" "READY=1" 20
wait_for "$WORK/service2.err" "the worker loop stalls now" 10
t_hang=$(now_s)
sleep 3
kill -0 "$(pid_of service2)" || fail "the service with a stalled worker died"
fed_before=$(awk '$2 == "WATCHDOG=1"' "$WORK/notify2.log" | wc -l)
fed_after=$(count_after "$WORK/notify2.log" "$t_hang" WATCHDOG=1)
[ "$fed_before" -ge 2 ] || fail "expected WATCHDOG=1 before the stall, got $fed_before"
[ "$fed_after" = 0 ] || fail "the stalled worker still fed the watchdog ($fed_after WATCHDOG=1 in the 3 s after the stall)"
stop service2 TERM
[ "$STOP_STATUS" = 0 ] || fail "fdi-service (stalled) exited with $STOP_STATUS on SIGTERM"
wait_for "$WORK/notify2.log" "STOPPING=1" 5
wait_exit listener2 5

# 3. without NOTIFY_SOCKET nothing is sent and the service runs as before
start service3 "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/service3.err" "group gyro: STALE \\(waiting for samples\\)" 20
grep -q "systemd watchdog" "$WORK/service3.err" && fail "a watchdog without WATCHDOG_USEC"
stop service3 TERM
[ "$STOP_STATUS" = 0 ] || fail "fdi-service without systemd exited with $STOP_STATUS"
log "PASS: READY=1, WATCHDOG=1 every 0.5 s from the worker loop and none once it stalls, STOPPING=1 on SIGTERM"
