#!/usr/bin/env bash
# Soak run (not a test, not in CI): one fdi-service with its Prometheus
# endpoint, fdi-sim publishing one group (configs/groups/aux_sensor.yaml, no fault, a constant
# turn) at RATE_HZ in real time, fdi-monitor --json printing every 10th recovered estimate.
# Every 60 s it records one CSV row (soak.csv): the service's RSS (VmRSS) and CPU, the epochs
# it published and saw, epochs lost in that minute, incomplete epochs, ingest-queue overruns,
# rejected samples, the end-to-end latency percentiles of the monitor's recovered lines of that
# minute, the histogram's p50/p99 from the bucket deltas, and the machine's load average (the
# machine may be shared: the load says by how much). At the end, summary.txt: RSS over the
# first vs last 5 minutes and its slope, total lost epochs (simulator's count vs service's),
# latency percentiles per 10 minutes.
#
# usage: bash scripts/soak.sh BUILD_DIR [MINUTES=30] [RATE_HZ=1000]
#   SOAK_OUT=DIR   where the CSV, summary and logs go (default /tmp/soak-run)
#   SOAK_DOMAIN=N  DDS domain (default 149)
#   SOAK_EVERY_S=S seconds per row (default 60; a short try run can use less)
# Every process is started through tests/integration/lib.sh's `start` and reaped on exit.
# The whole script is one brace group, read before it runs: editing the file during a soak run
# does not change the run.
{
if [ $# -lt 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
ROOT=$(cd "$(dirname "$0")/.." && pwd)
MINUTES=${2:-30}
RATE=${3:-1000}
EVERY=${SOAK_EVERY_S:-60}
OUT=${SOAK_OUT:-/tmp/soak-run}
mkdir -p "$OUT"
OUT=$(cd "$OUT" && pwd)
export TMPDIR="$OUT"
source "$ROOT/tests/integration/lib.sh" "$1" "$ROOT/configs" "${SOAK_DOMAIN:-149}"
KEEP_WORK=1  # the logs are the run's record
CSV="$OUT/soak.csv"
SUMMARY="$OUT/summary.txt"
GROUP="$CONFIGS/groups/aux_sensor.yaml"
ROWS=$(( MINUTES * 60 / EVERY ))
[ "$ROWS" -ge 1 ] || fail "MINUTES x 60 must be at least SOAK_EVERY_S ($EVERY)"
EVERY_N=10

cat >"$WORK/service.yaml" <<YAML
service:
  name: soak-service
  log_level: info
  heartbeat_ms: 1000
  deadline_ms: 200
  liveliness_lease_ms: 1000
  metrics: {listen: "127.0.0.1:0"}
  groups:
    - {id: gyro, quantity: angular_rate, config: $GROUP}
YAML
# the simulator runs a little longer than the soak so that the last row still sees samples
steady_scenario "$WORK/scenario.yaml" soak $(( MINUTES * 60 + 30 )) 16 "$GROUP"

log "soak: $MINUTES min at $RATE Hz, domain $DOMAIN, logs in $WORK"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/service.err" "Prometheus endpoint on http://127.0.0.1:[0-9]+/metrics" 20
PORT=$(grep -Eo "Prometheus endpoint on http://127.0.0.1:[0-9]+" "$WORK/service.err" | grep -Eo '[0-9]+$')
URL="http://127.0.0.1:$PORT/metrics"
SVC_PID=$(pid_of service)
start monitor "$MONITOR" --domain "$DOMAIN" --json --recovered-every "$EVERY_N"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --rate "$RATE" --wait-readers 2
wait_for "$WORK/monitor.out" '"type":"recovered"' 30
log "soak: running (metrics $URL, service pid $SVC_PID)"

# one row: python reads the two metric snapshots, the new monitor lines and the process figures
ROW_PY=$(cat <<'PY'
import json, math, re, sys
prev_f, cur_f, mon, off_f, rss, cpu, load, minute, every, lat_f = sys.argv[1:11]
def metrics(path):
    d = {}
    try:
        for line in open(path):
            if line.startswith('#') or not line.strip(): continue
            name, _, val = line.rpartition(' ')
            d[name] = float(val)
    except FileNotFoundError:
        pass
    return d
def get(d, prefix, **labels):
    tot = 0.0
    for k, v in d.items():
        if not k.startswith(prefix + '{') and k != prefix: continue
        if all(f'{a}="{b}"' in k for a, b in labels.items()): tot += v
    return tot
P, C = metrics(prev_f), metrics(cur_f)
delta = lambda name, **l: get(C, name, **l) - get(P, name, **l)
epochs = delta('fdi_epochs_total', group='gyro')
seen = delta('fdi_group_last_epoch', group='gyro')
lost = max(0.0, seen - epochs) if P else 0.0
incomplete = delta('fdi_incomplete_epochs_total', group='gyro')
overruns = delta('fdi_ingest_queue_overruns_total')
rejected = delta('fdi_samples_total', group='gyro') - delta('fdi_samples_total', group='gyro', verdict='accepted')
# histogram quantiles from bucket deltas (linear inside a bucket)
buckets = []
for k in C:
    m = re.match(r'fdi_recovered_latency_seconds_bucket\{(.*)\}$', k)
    if not m or 'group="gyro"' not in k: continue
    le = re.search(r'le="([^"]+)"', k).group(1)
    buckets.append((math.inf if le == '+Inf' else float(le), C[k] - P.get(k, 0.0)))
buckets.sort()
def hq(q):
    if not buckets or buckets[-1][1] <= 0: return float('nan')
    n = buckets[-1][1] * q; lo_b, lo_c = 0.0, 0.0
    for b, c in buckets:
        if c >= n:
            if b == math.inf: return lo_b * 1e6
            return (lo_b + (b - lo_b) * ((n - lo_c) / max(c - lo_c, 1e-12))) * 1e6
        lo_b, lo_c = b, c
    return float('nan')
off = int(open(off_f).read() or 0) if True else 0
lat = []
with open(mon, 'rb') as f:
    f.seek(off); data = f.read()
end = data.rfind(b'\n') + 1
for line in data[:end].split(b'\n'):
    if b'"type":"recovered"' not in line: continue
    try: lat.append(json.loads(line)['end_to_end_ns'] / 1e3)
    except Exception: pass
open(off_f, 'w').write(str(off + end))
with open(lat_f, 'a') as f:
    f.write(''.join(f'{minute} {x:.1f}\n' for x in lat))
lat.sort()
pct = lambda q: lat[min(len(lat) - 1, int(q * len(lat)))] if lat else float('nan')
f1 = lambda x: 'nan' if x != x else f'{x:.1f}'
print(','.join([minute, rss, cpu, str(int(get(C, 'fdi_epochs_total', group='gyro'))), str(int(epochs)), str(int(lost)),
                str(int(incomplete)), str(int(overruns)), str(int(rejected)), str(len(lat)),
                f1(pct(0.5)), f1(pct(0.99)), f1(lat[-1] if lat else float('nan')), f1(hq(0.5)), f1(hq(0.99)), load]))
PY
)
cpu_ticks() { awk '{print $14 + $15}' "/proc/$SVC_PID/stat"; }
echo "minute,rss_kib,cpu_pct,epochs_total,epochs,lost,incomplete,overruns,rejected,latency_n,p50_us,p99_us,max_us,hist_p50_us,hist_p99_us,load1" >"$CSV"
: >"$WORK/prev.prom"
curl -s --max-time 5 "$URL" >"$WORK/prev.prom" || true
wc -c <"$WORK/monitor.out" >"$WORK/mon.off"
TICKS=$(getconf CLK_TCK)
last_ticks=$(cpu_ticks)
t_next=$(( $(date +%s) + EVERY ))
for row in $(seq 1 "$ROWS"); do
  while [ "$(date +%s)" -lt "$t_next" ]; do sleep 1; done
  t_next=$(( t_next + EVERY ))
  kill -0 "$SVC_PID" 2>/dev/null || fail "fdi-service died at row $row"
  kill -0 "$(pid_of sim)" 2>/dev/null || fail "fdi-sim ended before the soak did (row $row)"
  kill -0 "$(pid_of monitor)" 2>/dev/null || fail "fdi-monitor died at row $row"
  rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$SVC_PID/status")
  ticks=$(cpu_ticks)
  cpu=$(awk -v a="$last_ticks" -v b="$ticks" -v hz="$TICKS" -v s="$EVERY" 'BEGIN {printf "%.1f", 100 * (b - a) / hz / s}')
  last_ticks=$ticks
  curl -s --max-time 5 "$URL" >"$WORK/cur.prom" || log "soak: scrape failed at row $row"
  load=$(cut -d' ' -f1 /proc/loadavg)
  python3 -c "$ROW_PY" "$WORK/prev.prom" "$WORK/cur.prom" "$WORK/monitor.out" "$WORK/mon.off" "$rss" "$cpu" "$load" \
    "$(awk -v r="$row" -v e="$EVERY" 'BEGIN {printf "%g", r * e / 60}')" "$EVERY" "$WORK/latency.txt" >>"$CSV"
  cp "$WORK/cur.prom" "$WORK/prev.prom"
  log "soak: $(tail -n 1 "$CSV")"
done

# the end: stop the simulator (its own count of epochs sent), let the service drain, then count
stop sim INT
sim_epochs=$(grep -Eo 'published [0-9]+ epochs' "$WORK/sim.err" | grep -Eo '[0-9]+' || echo "?")
sleep 2
curl -s --max-time 5 "$URL" >"$WORK/final.prom" || true
stop monitor INT
mon_status=$STOP_STATUS
stop service INT
svc_status=$STOP_STATUS
python3 - "$CSV" "$WORK/final.prom" "$sim_epochs" "$MINUTES" "$RATE" "$svc_status" "$mon_status" "$WORK/latency.txt" >"$SUMMARY" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
final = {}
for line in open(sys.argv[2]):
    if line.startswith('#') or not line.strip(): continue
    k, _, v = line.rpartition(' '); final[k] = float(v)
def one(prefix, sub=''):
    return sum(v for k, v in final.items() if (k == prefix or k.startswith(prefix + '{')) and sub in k)
sim_epochs, minutes, rate, svc_rc, mon_rc = sys.argv[3:8]
pub = int(one('fdi_epochs_total'))
ACCEPTED = 'verdict="accepted"'
print(f"soak: {minutes} min at {rate} Hz, one group (aux_sensor.yaml, 5 channels), {len(rows)} rows")
print(f"exit status at SIGINT: service {svc_rc}, monitor {mon_rc}")
seen = int(one('fdi_group_last_epoch')) + 1
print(f"epochs: simulator sent {sim_epochs}, service saw epochs 0..{seen - 1} ({seen}), published {pub}"
      + (f"; sent - published = {int(sim_epochs) - pub} (includes the epochs the filter chain takes before its first "
         f"estimate; the rows' lost column, seen but not published per row, does not)" if sim_epochs.isdigit() else ""))
print(f"lost in rows (seen but not published): {sum(int(r['lost']) for r in rows)}; "
      f"incomplete: {int(one('fdi_incomplete_epochs_total'))}; overruns: {int(one('fdi_ingest_queue_overruns_total'))}; "
      f"rejected: {int(one('fdi_samples_total') - one('fdi_samples_total', ACCEPTED))}")
rss = [(float(r['minute']), int(r['rss_kib'])) for r in rows]
k = max(1, min(5, len(rss) // 2))
first, last = rss[:k], rss[-k:]
mf, ml = sum(x for _, x in first) / k, sum(x for _, x in last) / k
n = len(rss); mx = sum(t for t, _ in rss) / n; my = sum(x for _, x in rss) / n
sxx = sum((t - mx) ** 2 for t, _ in rss)
slope = sum((t - mx) * (x - my) for t, x in rss) / sxx if sxx > 0 else 0.0
print(f"RSS: first {k} rows mean {mf:.0f} KiB, last {k} rows mean {ml:.0f} KiB, "
      f"change {ml - mf:+.0f} KiB; least-squares slope {slope:+.1f} KiB/min (min {min(x for _, x in rss)}, max {max(x for _, x in rss)})")
loads = [float(r['load1']) for r in rows]
cpus = [float(r['cpu_pct']) for r in rows]
print(f"load average (1 min) during the run: min {min(loads):.2f}, median {sorted(loads)[len(loads)//2]:.2f}, max {max(loads):.2f}; "
      f"service CPU median {sorted(cpus)[len(cpus)//2]:.1f} %")
lat = {}
for line in open(sys.argv[8]):
    m, x = line.split(); lat.setdefault(float(m), []).append(float(x))
print("latency (monitor end_to_end_ns of every 10th recovered line), per 10 minutes:")
print("  minutes  |      n | p50 us | p99 us | p99.9 us | max us | histogram p99 us (max of rows)")
for s in range(0, int(math.ceil(float(rows[-1]['minute']))), 10):
    xs = sorted(x for m, v in lat.items() if s < m <= s + 10 for x in v)
    if not xs: continue
    q = lambda p: xs[min(len(xs) - 1, int(p * len(xs)))]
    hp = [float(r['hist_p99_us']) for r in rows if s < float(r['minute']) <= s + 10 and r['hist_p99_us'] != 'nan']
    print(f"  {s:3d}-{s + 10:<3d}  | {len(xs):6d} | {q(0.5):6.0f} | {q(0.99):6.0f} | {q(0.999):8.0f} | {xs[-1]:6.0f} | "
          + (f"{max(hp):.0f}" if hp else "n/a"))
PY
cat "$SUMMARY"
log "soak: CSV $CSV, summary $SUMMARY, logs $WORK"
exit
}
