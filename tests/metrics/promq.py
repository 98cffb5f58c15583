#!/usr/bin/env python3
"""Asks a Prometheus server through its HTTP API (/-/ready, /api/v1/query, /api/v1/alerts) for
tests/metrics/prometheus_scrape.sh; the standard library only, one process for every check (a
Python start costs up to a second on a loaded 2-core machine).

  promq.py URL ready TIMEOUT_S           waits until /-/ready answers 200
  promq.py URL up JOB TIMEOUT_S          waits until up{job=JOB} == 1
  promq.py URL fault-run GROUP ALERT SERVICE_LOG
      the checks of one run in which GROUP goes NOMINAL, then a channel is isolated (docs in the
      shell script); SERVICE_LOG is the service's stderr (its detection line's time).
Prints one line per step; exit 0 when every check passed, 1 otherwise (with what was seen)."""
import datetime
import json
import re
import sys
import time
import urllib.parse
import urllib.request

T0 = time.time()


def say(msg):
    print(f"[promq +{time.time() - T0:5.2f} s] {msg}", flush=True)


class Failed(Exception):
    pass


def get(url):
    with urllib.request.urlopen(url, timeout=5) as r:
        return json.load(r)


def value(base, expr):
    data = get(base + "/api/v1/query?" + urllib.parse.urlencode({"query": expr}))
    if data.get("status") != "success":
        raise Failed(f"query {expr!r}: {data}")
    result = data["data"]["result"]
    return None if not result else float(result[0]["value"][1])


def alerts(base, name):
    data = get(base + "/api/v1/alerts")
    return [a for a in data["data"]["alerts"] if a["labels"].get("alertname") == name]


def poll(what, timeout_s, probe):
    """Calls probe() every 0.2 s until it returns (True, x); returns x. Raises Failed with the
    last thing seen after timeout_s."""
    end = time.time() + timeout_s
    seen = None
    while True:
        ok, seen = probe()
        if ok:
            return seen
        if time.time() >= end:
            raise Failed(f"timed out after {timeout_s} s waiting for {what}; last seen: {seen}")
        time.sleep(0.2)


def wait_value(base, expr, test, timeout_s, what):
    def probe():
        v = value(base, expr)
        return v is not None and test(v), v
    return poll(f"{expr} {what}", timeout_s, probe)


def fault_run(base, group, alert, service_log):
    accepted = f'fdi_samples_total{{group="{group}",verdict="accepted"}}'
    state = lambda s: f'fdi_group_state{{group="{group}",state="{s}"}}'
    # before the fault: samples counted, NOMINAL, the alert resolved (STALE at start fired it)
    a1 = wait_value(base, accepted, lambda v: v > 0, 6, "> 0")
    say(f"accepted samples: {a1:.0f}")
    wait_value(base, state("NOMINAL"), lambda v: v == 1, 6, "== 1")
    say("NOMINAL")
    poll(f"no active {alert}", 4, lambda: (lambda a: (not a, a))(alerts(base, alert)))
    quiet_at = time.time()
    say(f"no {alert} active")
    a2 = wait_value(base, accepted, lambda v: v > a1, 3, f"> {a1}")
    say(f"accepted samples grow: {a1:.0f} -> {a2:.0f}")
    # after the isolation: the alert fires with state ISOLATED; the state series says so
    def firing():
        got = alerts(base, alert)
        hit = [a for a in got if a["state"] == "firing" and a["labels"].get("state") == "ISOLATED"
               and a["labels"].get("group") == group]
        return bool(hit), (hit[0]["labels"] if hit else got)
    labels = poll(f"{alert} firing with state=ISOLATED", 12, firing)
    say(f"{alert} firing: {json.dumps(labels, sort_keys=True)}")
    wait_value(base, state("ISOLATED"), lambda v: v == 1, 3, "== 1")
    checks = {
        state("NOMINAL"): lambda v: v == 0,
        f'fdi_isolated_channels{{group="{group}"}}': lambda v: v == 1,
        f'fdi_epochs_total{{group="{group}"}}': lambda v: v > 300,
        f'histogram_quantile(0.99, sum by (le) (rate(fdi_recovered_latency_seconds_bucket{{group="{group}"}}[5s])))':
            lambda v: 0 < v < 1,
    }
    for expr, test in checks.items():
        v = value(base, expr)
        if v is None or not test(v):
            raise Failed(f"{expr} = {v}")
        say(f"{expr} = {v:.6g}")
    # the quiet moment came before the service detected the fault (its log's local time)
    with open(service_log) as f:
        m = re.search(r"^\[([^\]]+)\] .*NOMINAL -> FAULT_DETECTED", f.read(), re.M)
    if not m:
        raise Failed("no NOMINAL -> FAULT_DETECTED in the service log")
    detected = datetime.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S.%f").timestamp()
    if quiet_at >= detected:
        raise Failed(f"the no-alert check came {quiet_at - detected:.2f} s after the detection")
    say(f"the no-alert check came {detected - quiet_at:.2f} s before the detection")


def main(argv):
    base, cmd, args = argv[1].rstrip("/"), argv[2], argv[3:]
    try:
        if cmd == "ready":
            def ready():
                try:
                    with urllib.request.urlopen(base + "/-/ready", timeout=2) as r:
                        return r.status == 200, r.status
                except OSError as e:
                    return False, str(e)
            poll("/-/ready", float(args[0]), ready)
        elif cmd == "up":
            wait_value(base, f'up{{job="{args[0]}"}}', lambda v: v == 1, float(args[1]), "== 1")
            say(f"target of job {args[0]} up")
        elif cmd == "fault-run":
            fault_run(base, *args)
        else:
            print(__doc__)
            return 2
    except Failed as e:
        print(f"promq: {e}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
