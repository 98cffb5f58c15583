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
KEEP_WORK=${FDI_KEEP_WORK:-0}
# Shared memory: each test accounts for its own files in /dev/shm only, so that DDS tests can
# run side by side. Fast DDS keeps there the ports of a domain (fastrtps_port<N>, its _el/_sl
# lock files, sem.fastrtps_port<N>_mutex; N in 7400+250*DOMAIN .. +249) and each participant's
# segment (fastrtps_<16 characters> and its _el lock).
# - Under private_shm.sh (FDI_PRIVATE_SHM=1, what ctest runs as root): this test has a /dev/shm
#   of its own, empty at the start; every file in it is this test's.
# - Otherwise (the machine's /dev/shm): this test's files are its domain's ports and the
#   segments its own processes had open (shm_note reads /proc/PID/maps and fds when `stop`,
#   `wait_exit` and `cleanup` see them alive; $WORK/shm_owned).
# Zombies of this test's domain (a port whose owner died, e.g. an earlier run killed -9) are
# removed first: with such zombies a new participant was seen to leave one segment behind after
# a clean stop (stop 12), which the leftover check would report.
SHM_OWNED="$WORK/shm_owned"
: >"$SHM_OWNED"
shm_stem() { sed -E 's/^sem\.//; s/_(el|sl|mutex)$//'; }
# shm_note PID: records the /dev/shm files the (live) process PID has mapped or open
shm_note() {
  [ "${FDI_PRIVATE_SHM:-0}" = 1 ] && return 0
  { grep -o '/dev/shm/[^ ]*' "/proc/$1/maps" 2>/dev/null || true
    ls -l "/proc/$1/fd" 2>/dev/null | grep -o '/dev/shm/[^ ]*' || true; } |
    sed 's|^/dev/shm/||' | shm_stem | sort -u >>"$SHM_OWNED" || true
}
# shm_mine: the names in /dev/shm that are this test's (see above)
shm_mine() {
  local lo=$((7400 + 250 * DOMAIN)) hi=$((7400 + 250 * DOMAIN + 249))
  if [ "${FDI_PRIVATE_SHM:-0}" = 1 ]; then ls /dev/shm 2>/dev/null || true; return 0; fi
  ls /dev/shm 2>/dev/null | awk -v lo="$lo" -v hi="$hi" -v owned="$SHM_OWNED" '
    BEGIN { while ((getline l < owned) > 0) mine[l] = 1 }
    { stem = $0; sub(/^sem\./, "", stem); sub(/_(el|sl|mutex)$/, "", stem)
      if (stem in mine) { print; next }
      if (stem ~ /^fastrtps_port[0-9]+$/) { n = substr(stem, 14) + 0; if (n >= lo && n <= hi) print } }' || true
}
# shm_clean_zombies: removes this test's files whose lock file nobody holds (their owner is gone)
shm_clean_zombies() {
  local f stem
  for f in $(shm_mine); do
    case "$f" in *_el|*_sl) ;; *) continue ;; esac
    [ -e "/dev/shm/$f" ] || continue
    flock -n -x "/dev/shm/$f" true 2>/dev/null || continue   # held: its owner is alive
    stem=$(shm_stem <<<"$f")
    rm -f "/dev/shm/$stem" "/dev/shm/${stem}_el" "/dev/shm/${stem}_sl" "/dev/shm/sem.${stem}_mutex"
  done
}
shm_clean_zombies
SHM_BEFORE=$(shm_mine | sort || true)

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
  shm_note "$pid"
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
    shm_note "$pid"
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

# Removes this test's shared-memory files left by a process killed with -9: its domain's ports
# and its processes' segments. Only once every process of the domain has stopped: a live
# participant's port files must stay.
clean_domain_shm() {
  local f
  for f in $(shm_mine); do rm -f "/dev/shm/$f"; done
}

# This test's new files in /dev/shm since it started (must be none after a clean shutdown).
new_shm_files() { comm -13 <(echo "$SHM_BEFORE") <(shm_mine | sort) | grep -v '^$' || true; }

cleanup() {
  local name
  for name in "${!PIDS[@]}"; do
    shm_note "${PIDS[$name]}"
    kill -INT "${PIDS[$name]}" 2>/dev/null || true
  done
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

# step_scenario FILE NAME DURATION_S SEED GROUP_CONFIG CHANNEL ONSET_S [MAGNITUDE_DEG_S]: one group
# "gyro", real time, the thesis's trajectory (eq. 4.1), a step of MAGNITUDE_DEG_S (default 0.1)
# on sensor CHANNEL (1-based) from ONSET_S on
step_scenario() {
  cat >"$1" <<YAML
scenario:
  name: $2
  duration_s: $3
  real_time: true
  start_delay_s: 0
  seed: $4
  trajectory: thesis_eq_4_1
  groups:
    - id: gyro
      config: $5
      faults: [{type: step, channel: $6, onset_s: $7, magnitude_deg_s: ${8:-0.1}}]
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
