#!/usr/bin/env python3
"""The recovered rate of a faulty flight against the same flight's without the fault.

usage: recovered_vs_clean.py RATE_HZ FAULTY_LINES FAULTY_T0_NS CLEAN_LINES CLEAN_T0_NS FROM_S TO_S
  *_LINES  a reader's lines for one group: imu t_ns=T stamp_ns=S frame=F w=X,Y,Z ... (rad/s)
  *_T0_NS  the stamp of the recording's row 0 in that replay (fdi-sim's log)
  FROM_S, TO_S  the part of the flight compared (s after row 0)
Each replay's message goes to the recording's row round((stamp - t0) x rate); per row both have,
the difference faulty - clean per axis (deg/s); per 0.25 s window of rows with at least 10 such
pairs, the median difference. Prints the windows compared, per axis the share of windows within
1 deg/s, the median and the largest of the windows' |median|. (Paired rows, not the median of each replay: a reader of the
sensor-data QoS loses some messages of a burst, and a median over the rest is biased when the
rate moves fast.)
"""
import math
import statistics
import sys


def rows(path, t0, rate, lo, hi):
    out = {}
    for line in open(path):
        if not line.startswith("imu "):
            continue
        f = dict(p.split("=", 1) for p in line.split()[1:] if "=" in p)
        row = round((int(f["stamp_ns"]) - t0) * rate / 1e9)
        if lo * rate <= row < hi * rate:
            out[row] = [math.degrees(float(v)) for v in f["w"].split(",")]
    return out


def main():
    if len(sys.argv) != 8:
        print(__doc__, file=sys.stderr)
        return 2
    rate = float(sys.argv[1])
    lo, hi = float(sys.argv[6]), float(sys.argv[7])
    faulty = rows(sys.argv[2], int(sys.argv[3]), rate, lo, hi)
    clean = rows(sys.argv[4], int(sys.argv[5]), rate, lo, hi)
    windows = {}
    for r in sorted(set(faulty) & set(clean)):
        windows.setdefault(int(r // (rate / 4)), []).append([faulty[r][a] - clean[r][a] for a in range(3)])
    medians = [[statistics.median(d[a] for d in w) for a in range(3)] for w in windows.values() if len(w) >= 10]
    n = len(medians)
    within = [sum(1 for m in medians if abs(m[a]) <= 1.0) / n if n else 0.0 for a in range(3)]
    worst = [max((abs(m[a]) for m in medians), default=0.0) for a in range(3)]
    typical = [statistics.median(abs(m[a]) for m in medians) if n else 0.0 for a in range(3)]
    print(f"windows={n} within1_x={within[0]:.3f} within1_y={within[1]:.3f} within1_z={within[2]:.3f} "
          f"median_x={typical[0]:.2f} median_y={typical[1]:.2f} median_z={typical[2]:.2f} "
          f"worst_x={worst[0]:.2f} worst_y={worst[1]:.2f} worst_z={worst[2]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
