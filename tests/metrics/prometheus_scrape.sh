#!/usr/bin/env bash
# GIVEN fdi-service with its Prometheus endpoint on loopback and the real Prometheus server
# (Debian's) scraping it every second with an alert rule FdiGroupNotNominal (for: 0s),
# WHEN fdi-sim steps gyro sensor 3 by 0.1 deg/s 5 s into its run,
# THEN through Prometheus's HTTP API: the target is up, the accepted-samples counter grows, the
# alert is not firing while the group is NOMINAL before the fault, and fires with
# state="ISOLATED" after the isolation, which the group-state series also says; the latency
# histogram answers histogram_quantile. Also: promtool accepts the rule file (and refuses a
# broken one), a bad `metrics.listen` is exit 2 with file:line and key, a taken port is exit 1
# before the service joins the domain.
# usage: prometheus_scrape.sh BUILD_DIR CONFIG_DIR DOMAIN
source "$(dirname "$0")/../integration/lib.sh" "$1" "$2" "$3"
HERE=$(cd "$(dirname "$0")" && pwd)
PROMQ="python3 $HERE/promq.py"
command -v prometheus >/dev/null || fail "no prometheus server (Debian package prometheus; scripts/bootstrap.sh installs it)"
command -v promtool >/dev/null || fail "no promtool (Debian package prometheus)"
GROUP="$CONFIGS/groups/aux_sensor.yaml"

# two free loopback TCP ports, chosen now (the kernel's, released just before use)
read -r MPORT PPORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])
for x in s: x.close()')
PROM="http://127.0.0.1:$PPORT"

cat >"$WORK/rules.yml" <<'YAML'
groups:
  - name: fdi
    rules:
      - alert: FdiGroupNotNominal
        expr: fdi_group_state{state!="NOMINAL"} == 1
        for: 0s
        labels: {severity: page}
        annotations:
          summary: "group {{ $labels.group }} of {{ $labels.service }} is {{ $labels.state }}"
YAML
promtool check rules "$WORK/rules.yml" >"$WORK/promtool.out" 2>&1 || fail "promtool refuses the rule file: $(cat "$WORK/promtool.out")"
sed 's/== 1$/== 1 +/' "$WORK/rules.yml" >"$WORK/broken_rules.yml"
promtool check rules "$WORK/broken_rules.yml" >/dev/null 2>&1 && fail "promtool accepted a broken rule expression"
cat >"$WORK/prometheus.yml" <<YAML
global: {scrape_interval: 1s, evaluation_interval: 1s}
rule_files: [$WORK/rules.yml]
scrape_configs:
  - job_name: fdi
    static_configs: [{targets: ["127.0.0.1:$MPORT"]}]
YAML
promtool check config "$WORK/prometheus.yml" >"$WORK/promtool.out" 2>&1 || fail "promtool refuses the config: $(cat "$WORK/promtool.out")"

# config errors: exit 2, one line naming file:line and the key (no DDS entity is made)
service_config "$WORK/bad.yaml" "$GROUP"
echo '  metrics: {listen: "127.0.0.1:99999"}' >>"$WORK/bad.yaml"
rc=0; "$SERVICE" --config "$WORK/bad.yaml" --domain "$DOMAIN" >"$WORK/bad.out" 2>&1 || rc=$?
[ "$rc" = 2 ] || fail "a bad metrics.listen exited $rc, expected 2: $(cat "$WORK/bad.out")"
grep -q "bad.yaml:9: key 'service.metrics.listen'" "$WORK/bad.out" || fail "no file:line: key in: $(cat "$WORK/bad.out")"
service_config "$WORK/service.yaml" "$GROUP"
echo "  metrics: {listen: \"127.0.0.1:$MPORT\"}" >>"$WORK/service.yaml"
rc=0; "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" --metrics-listen localhost:1 >"$WORK/bad.out" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q -- "--metrics-listen: 'localhost' is not an IPv4 address" "$WORK/bad.out" ||
  fail "--metrics-listen localhost:1 exited $rc: $(cat "$WORK/bad.out")"

step_scenario "$WORK/scenario.yaml" metrics 11 5 "$GROUP" 3 5.0
# Prometheus first: it scrapes its targets only from its first target reload, ~5 s after start
start prometheus prometheus --config.file "$WORK/prometheus.yml" --storage.tsdb.path "$WORK/tsdb" \
  --web.listen-address "127.0.0.1:$PPORT"
start service "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN"
wait_for "$WORK/service.err" "metrics: Prometheus endpoint on http://127.0.0.1:$MPORT/metrics" 10
# a second instance on the same port: exit 1 with the address, before it makes any DDS entity
rc=0; "$SERVICE" --config "$WORK/service.yaml" --domain "$DOMAIN" >"$WORK/clash.out" 2>&1 || rc=$?
[ "$rc" = 1 ] && grep -q "metrics: cannot listen on 127.0.0.1:$MPORT" "$WORK/clash.out" ||
  fail "a second endpoint on port $MPORT exited $rc: $(cat "$WORK/clash.out")"
grep -q "on domain" "$WORK/clash.out" && fail "the clashing instance joined the domain first: $(cat "$WORK/clash.out")"

$PROMQ "$PROM" ready 15 || fail "prometheus did not get ready"
$PROMQ "$PROM" up fdi 15 || fail "the service's target is not up in Prometheus"
start sim "$SIM" --scenario "$WORK/scenario.yaml" --domain "$DOMAIN" --wait-readers 1 --quiet
$PROMQ "$PROM" fault-run gyro FdiGroupNotNominal "$WORK/service.err" || fail "Prometheus's view of the run"
grep -q "isolated sensor 3 (channel_id 2)" "$WORK/service.err" || fail "the service did not isolate sensor 3"

stop sim  # done: no need to run the scenario to its end
[ "$STOP_STATUS" = 0 ] || fail "fdi-sim exited with $STOP_STATUS on SIGINT"
stop prometheus
stop service
[ "$STOP_STATUS" = 0 ] || fail "fdi-service exited with $STOP_STATUS on SIGINT"
grep -q "stopped cleanly" "$WORK/service.err" || fail "no clean-stop line in the service log"
# this domain's segments only (other tests may run on other domains meanwhile)
left=$(new_shm_files | awk -v lo=$((7400 + 250 * DOMAIN)) -v hi=$((7649 + 250 * DOMAIN)) '
  { n = $0; sub(/.*fastrtps_port/, "", n); n += 0; if (n >= lo && n <= hi) print }')
[ -z "$left" ] || fail "shared memory left behind: $left"
echo "PASS: Prometheus scraped fdi-service, FdiGroupNotNominal fired on ISOLATED only"
