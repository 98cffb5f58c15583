# Shared helpers for the end-to-end DDS tests. Usage from a test script:
#   source lib.sh BUILD_DIR CONFIG_DIR DOMAIN
# Every process is started through `start`, so it is reaped (SIGINT, then SIGKILL) on exit;
# only processes this script started are ever signalled, by PID.
set -Eeuo pipefail
# Any command that fails unexpectedly says where, and the logs are kept.
trap 'echo "FAIL: line $LINENO: \"$BASH_COMMAND\" exited with status $?"; dump; KEEP_WORK=1' ERR
BUILD=$(cd "$1" && pwd)
CONFIGS=$(cd "$2" && pwd)
# FDI_TEST_DOMAIN_OFFSET moves every test's domain (one build's suite beside another's, e.g.
# the ThreadSanitizer run beside a release run): ids must stay within 0..232 (UDP ports), so a
# moved id wraps around in 0..232 (offset -120: 120..227 -> 0..107, 108..119 -> 221..232).
DOMAIN=$(( ($3 + ${FDI_TEST_DOMAIN_OFFSET:-0} + 233) % 233 ))
# Under ASan: Fast DDS 2.9.1 itself frees a statistics writer with the wrong delete size
# (new-delete-type-mismatch inside libfastrtps, not in our code), so that one check is off for
# these processes; leaks inside libfastrtps/libfastcdr are suppressed, ours are still reported.
if [ -n "${ASAN_OPTIONS:-}" ]; then
  export ASAN_OPTIONS="$ASAN_OPTIONS:new_delete_type_mismatch=0"
  export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lsan_fastdds.supp"
fi
# Under ThreadSanitizer (scripts/run-tsan.sh): races inside Fast DDS itself are suppressed (each
# justified in tsan_fastdds.supp), unless the caller gave its own suppressions file.
if [ -n "${TSAN_OPTIONS:-}" ] && [[ "$TSAN_OPTIONS" != *suppressions=* ]]; then
  export TSAN_OPTIONS="$TSAN_OPTIONS:suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/tsan_fastdds.supp"
fi
# FDI_TEST_TIME_SCALE=N (an integer, default 1) multiplies every timeout of wait_for,
# wait_for_after, wait_exit and stop (a sanitizer build runs several times slower).
TIME_SCALE=${FDI_TEST_TIME_SCALE:-1}
SERVICE="$BUILD/bin/fdi-service"
SIM="$BUILD/bin/fdi-sim"
MONITOR="$BUILD/bin/fdi-monitor"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/fdi-it.XXXXXX")
declare -A PIDS=()
# Segments of processes killed earlier (SIGKILL, by this suite's restart test or by anyone)
# are removed first: with such zombies in /dev/shm, a new participant was seen to leave one
# segment behind after a clean stop (stop 12), which the leftover check below would report.
command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
SHM_BEFORE=$(ls /dev/shm 2>/dev/null | sort || true)
KEEP_WORK=${FDI_KEEP_WORK:-0}

log() { echo "[$(date +%H:%M:%S.%N | cut -c1-12)] $*"; }

dump() {
  for f in "$WORK"/*.out "$WORK"/*.err; do
    [ -s "$f" ] || continue
    echo "----- $(basename "$f") (last 25 lines)"
    tail -n 25 "$f"
  done
}

fail() {
  echo "FAIL: $*"
  dump
  KEEP_WORK=1
  exit 1
}

# start NAME CMD...: runs CMD in the background, output in $WORK/NAME.out/.err
start() {
  local name=$1
  shift
  "$@" >"$WORK/$name.out" 2>"$WORK/$name.err" &
  PIDS[$name]=$!
}

pid_of() { echo "${PIDS[$1]}"; }

# stop NAME [SIGNAL]: signals the process, waits up to 15 s (x TIME_SCALE), sets STOP_STATUS
stop() {
  local name=$1 sig=${2:-INT} pid=${PIDS[$1]:-}
  STOP_STATUS=0
  [ -n "$pid" ] || return 0
  kill -s "$sig" "$pid" 2>/dev/null || true
  for _ in $(seq $((150 * TIME_SCALE))); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    unset "PIDS[$name]"
    STOP_STATUS=124
    return 0
  fi
  wait "$pid" 2>/dev/null && STOP_STATUS=0 || STOP_STATUS=$?
  unset "PIDS[$name]"
}

# wait_exit NAME TIMEOUT_S: waits for a process to end by itself, sets STOP_STATUS
wait_exit() {
  local name=$1 t=$2 pid=${PIDS[$1]}
  for _ in $(seq $((t * 10 * TIME_SCALE))); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && fail "$name did not finish within $t s"
  wait "$pid" 2>/dev/null && STOP_STATUS=0 || STOP_STATUS=$?
  unset "PIDS[$name]"
}

# wait_for FILE PATTERN TIMEOUT_S: polls until grep -E finds PATTERN in FILE
wait_for() {
  local file=$1 pattern=$2 t=$3
  for _ in $(seq $((t * 20 * TIME_SCALE))); do
    grep -Eq -- "$pattern" "$file" 2>/dev/null && return 0
    sleep 0.05
  done
  fail "timed out after $t s waiting for /$pattern/ in $(basename "$file")"
}

# wait_for_after FILE LINE PATTERN TIMEOUT_S: like wait_for, on the lines after line LINE only;
# prints the first matching line
wait_for_after() {
  local file=$1 from=$2 pattern=$3 t=$4 hit
  for _ in $(seq $((t * 20 * TIME_SCALE))); do
    hit=$(tail -n +$((from + 1)) "$file" | grep -E -m1 -- "$pattern" || true)
    if [ -n "$hit" ]; then
      echo "$hit"
      return 0
    fi
    sleep 0.05
  done
  fail "timed out after $t s waiting for /$pattern/ after line $from of $(basename "$file")"
}

# field JSON_LINE KEY: the first scalar field KEY of one of the monitor's JSON lines
# (no `| head` anywhere: under pipefail, a writer cut off by head's early exit fails the line)
field() {
  local all
  all=$(grep -o "\"$2\":\"\{0,1\}[^,\"}]*" <<<"$1") || true
  all=${all%%$'\n'*}
  sed 's/^"[^"]*":"\{0,1\}//' <<<"$all"
}

# last_health GROUP: the last health line of a group the monitor printed
last_health() { grep "\"type\":\"health\",\"group_id\":\"$1\"" "$WORK/monitor.out" | tail -n 1; }

# Removes the shared-memory files of this test's own domain left by a process killed with -9.
# Only once every process of the domain has stopped: a live participant's port files must stay.
clean_domain_shm() {
  local lo=$((7400 + 250 * DOMAIN)) hi=$((7400 + 250 * DOMAIN + 249)) f n
  for f in /dev/shm/fastrtps_port* /dev/shm/sem.fastrtps_port*; do
    [ -e "$f" ] || continue
    n=$(basename "$f" | sed -n 's/.*fastrtps_port\([0-9]*\).*/\1/p')
    [ -n "$n" ] && [ "$n" -ge "$lo" ] && [ "$n" -le "$hi" ] && rm -f "$f"
  done
  command -v fastdds >/dev/null && fastdds shm clean >/dev/null 2>&1 || true
}

# New files in /dev/shm since the test started (must be none after a clean shutdown).
new_shm_files() { comm -13 <(echo "$SHM_BEFORE") <(ls /dev/shm 2>/dev/null | sort || true) | grep -v '^$' || true; }

cleanup() {
  local name
  for name in "${!PIDS[@]}"; do kill -INT "${PIDS[$name]}" 2>/dev/null || true; done
  sleep 0.5
  for name in "${!PIDS[@]}"; do
    kill -9 "${PIDS[$name]}" 2>/dev/null || true
    wait "${PIDS[$name]}" 2>/dev/null || true
  done
  if [ "$KEEP_WORK" = 1 ]; then echo "logs kept in $WORK"; else rm -rf "$WORK"; fi
}
trap cleanup EXIT

# steady_scenario FILE NAME DURATION_S SEED GROUP_CONFIG: one group "gyro", real time, a
# constant turn rate (0.1, 0.2, 0.3) deg/s, no fault
steady_scenario() {
  cat >"$1" <<YAML
scenario:
  name: $2
  duration_s: $3
  real_time: true
  start_delay_s: 0
  seed: $4
  trajectory: {constant_deg_s: [0.1, 0.2, 0.3]}
  groups:
    - {id: gyro, config: $5}
YAML
}

# service_config FILE GROUP_CONFIG [HEARTBEAT_MS] [DEADLINE_MS]
service_config() {
  cat >"$1" <<YAML
service:
  name: it-service
  log_level: ${LOG_LEVEL:-info}
  heartbeat_ms: ${3:-500}
  deadline_ms: ${4:-200}
  liveliness_lease_ms: 1000
  groups:
    - {id: gyro, quantity: angular_rate, config: $2}
YAML
}
