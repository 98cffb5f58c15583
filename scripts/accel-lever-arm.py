#!/usr/bin/env python3
"""Accelerometer disagreement on the quadrotor-mimu flights, and how much of it is the lever arm.

The measurement behind docs/real-data.md, section "Accelerometers" (stdlib only, no numpy):

  d_u(t) = a_u(t) - mean of the other units' a(t), per axis, its mean over the recording removed
           (the per-flight offset; nothing else: no time alignment, no filtering)

and its largest |mean| over sliding windows of 0.25 ... 4 s. Then the lever arm: units at
different places r_u on a rigid body rotating at w with angular acceleration al measure
specific forces that differ by (al x + w x w x) (r_u - r_v). With w the mean of the four units'
gyros (rad/s) and al its central difference (after a 0.1 s mean), the positions r_u (relative to
the array's mean) are fitted by least squares on the 0.1 s means of d_u, pooled over every
recording, and the windowed maxima are measured again with that effect taken out. The fit is
in-sample, so the reduction it shows is an upper bound of what compensation could give.

Usage: scripts/accel-lever-arm.py [data/quadrotor-mimu]   (reads horizontal/path_* and raw/)
"""
import csv
import glob
import gzip
import math
import os
import sys

WINDOWS_S = [0.25, 0.5, 1.0, 2.0, 4.0]
DEG = math.pi / 180.0


def read_csv(path):
    with gzip.open(path, "rt") if path.endswith(".gz") else open(path) as f:
        rows = list(csv.reader(f))
    head = [h.strip() for h in rows[0]]
    idx = {h: i for i, h in enumerate(head)}
    return idx, rows[1:]


def unit_rows(path, time_col):
    idx, rows = read_csv(path)
    out = []
    for r in rows:
        try:
            t = float(r[idx[time_col]])
            acc = [float(r[idx[c]]) for c in ("Acc_X", "Acc_Y", "Acc_Z")]
            gyr = [float(r[idx[c]]) for c in ("Gyr_X", "Gyr_Y", "Gyr_Z")]
        except (ValueError, IndexError):
            out.append(None)
            continue
        if not all(math.isfinite(v) for v in acc + gyr):
            out.append(None)
            continue
        out.append((t, acc, gyr))
    return out


def load_path(d):
    """Row matching (the paths' files start at the same instant)."""
    units = [unit_rows(p, "time") for p in sorted(glob.glob(os.path.join(d, "IMU_*.csv*")))]
    n = min(len(u) for u in units)
    lead = min(next(i for i, r in enumerate(u) if r and any(r[1] + r[2])) for u in units)
    epochs = []
    last = [None] * len(units)
    for i in range(lead, n):
        rs = [u[i] for u in units]
        ok = True
        for j, r in enumerate(rs):
            if r is None or (last[j] is not None and not r[0] > last[j]):
                ok = False
            else:
                last[j] = r[0]
        epochs.append(rs if ok else None)
    return epochs


def load_raw(d):
    """Timestamp matching on SampleTimeFine (us, 8333 us grid)."""
    units = []
    for p in sorted(glob.glob(os.path.join(d, "Xsens_DOT*.csv*"))):
        rows = [r for r in unit_rows(p, "SampleTimeFine") if r is not None and any(r[1] + r[2])]
        units.append({round(r[0] / 8333.0): r for r in rows})
    keys = sorted(set.intersection(*[set(u) for u in units]))
    return [[u[k] for u in units] for k in range(keys[0], keys[-1] + 1) if all(k in u for u in units)] if keys else []


def moving_mean(x, n):
    """Centred mean over n samples (shorter at the ends)."""
    c = [0.0]
    for v in x:
        c.append(c[-1] + v)
    h = n // 2
    out = []
    for i in range(len(x)):
        a, b = max(0, i - h), min(len(x), i + h + 1)
        out.append((c[b] - c[a]) / (b - a))
    return out


def max_window_mean(x, n):
    c = [0.0]
    for v in x:
        c.append(c[-1] + v)
    return max((abs(c[i + n] - c[i]) / n for i in range(len(x) - n + 1)), default=0.0)


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def lever_matrix(w, al):
    """K with K r = al x r + w x (w x r)."""
    cols = []
    for e in ([1, 0, 0], [0, 1, 0], [0, 0, 1]):
        v1 = cross(al, e)
        v2 = cross(w, cross(w, e))
        cols.append([v1[i] + v2[i] for i in range(3)])
    return [[cols[j][i] for j in range(3)] for i in range(3)]


def solve3(a, b):
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(3):
        p = max(range(c, 3), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(3):
            if r != c:
                f = m[r][c] / m[c][c]
                for k in range(c, 4):
                    m[r][k] -= f * m[c][k]
    return [m[i][3] / m[i][i] for i in range(3)]


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "data/quadrotor-mimu"
    recs = []
    for d in sorted(glob.glob(os.path.join(root, "horizontal", "path_*")), key=lambda p: int(p.rsplit("_", 1)[1])):
        recs.append((os.path.basename(d), load_path(d)))
    if os.path.isdir(os.path.join(root, "raw")):
        recs.append(("raw", load_raw(os.path.join(root, "raw"))))
    rate = 120.0
    lp = int(0.1 * rate) | 1
    prepared = []
    for name, ep in recs:
        good = [e for e in ep if e is not None]  # bad rows left out (a few in the whole set)
        U = len(good[0])
        n = len(good)
        acc = [[[e[u][1][a] for e in good] for a in range(3)] for u in range(U)]
        w = [[sum(e[u][2][a] for u in range(U)) / U * DEG for e in good] for a in range(3)]
        wl = [moving_mean(w[a], lp) for a in range(3)]
        al = [[(wl[a][min(n - 1, i + 1)] - wl[a][max(0, i - 1)]) * rate / 2 for i in range(n)] for a in range(3)]
        d = []
        for u in range(U):
            du = []
            for a in range(3):
                x = [acc[u][a][i] - sum(acc[v][a][i] for v in range(U) if v != u) / (U - 1) for i in range(n)]
                m = sum(x) / n
                du.append([v - m for v in x])
            d.append(du)
        K = [lever_matrix([w[a][i] for a in range(3)], [al[a][i] for a in range(3)]) for i in range(n)]
        Kl = [[moving_mean([K[i][r][c] for i in range(n)], lp) for c in range(3)] for r in range(3)]
        prepared.append((name, n, U, d, K, Kl, w))

    # fit s_u = (r_u - mean of the others' r) per unit, pooled: d_u(lp) ~ Kl s_u (offsets removed
    # per recording: the regressor's mean is removed as well)
    U = prepared[0][2]
    s = []
    for u in range(U):
        ata = [[0.0] * 3 for _ in range(3)]
        atb = [0.0] * 3
        for name, n, _, d, K, Kl, w in prepared:
            dl = [moving_mean(d[u][a], lp) for a in range(3)]
            km = [[sum(Kl[r][c]) / n for c in range(3)] for r in range(3)]
            for i in range(0, n, 3):
                for r in range(3):
                    row = [Kl[r][c][i] - km[r][c] for c in range(3)]
                    for c1 in range(3):
                        atb[c1] += row[c1] * dl[r][i]
                        for c2 in range(3):
                            ata[c1][c2] += row[c1] * row[c2]
        s.append(solve3(ata, atb))
    # positions relative to the array's mean: s_u = r_u - mean_{v!=u} r_v = (U / (U - 1)) r_u
    print("fitted lever arms (cm, relative to the array's mean position):")
    for u in range(U):
        print("  unit %d: %s" % (u + 1, ", ".join("%+.2f" % (100 * v * (U - 1) / U) for v in s[u])))

    print("\nlargest |window mean| of one unit's axis minus the mean of the others (m/s^2), per recording:")
    print("recording | " + " | ".join("%gs" % w for w in WINDOWS_S) + " | same, lever arm out | lever-arm part alone"
          " | rms sample to sample | peak |w| deg/s")
    tot = {k: [0.0] * len(WINDOWS_S) for k in ("raw", "comp", "lever")}
    for name, n, U, d, K, Kl, w in prepared:
        res = {k: [0.0] * len(WINDOWS_S) for k in tot}
        rms = 0.0
        for u in range(U):
            for a in range(3):
                x = d[u][a]
                p = [sum(K[i][a][c] * s[u][c] for c in range(3)) for i in range(n)]
                pm = sum(p) / n
                p = [v - pm for v in p]
                y = [x[i] - p[i] for i in range(n)]
                rms = max(rms, math.sqrt(sum(v * v for v in x) / n))
                for j, ws in enumerate(WINDOWS_S):
                    m = int(round(ws * rate))
                    res["raw"][j] = max(res["raw"][j], max_window_mean(x, m))
                    res["comp"][j] = max(res["comp"][j], max_window_mean(y, m))
                    res["lever"][j] = max(res["lever"][j], max_window_mean(p, m))
        for k in tot:
            tot[k] = [max(a, b) for a, b in zip(tot[k], res[k])]
        peak = max(math.sqrt(sum(w[a][i] ** 2 for a in range(3))) for i in range(n)) / DEG
        print("%s | %s | %s | %s | %.2f | %.0f" % (name, " ".join("%.2f" % v for v in res["raw"]),
                                                   " ".join("%.2f" % v for v in res["comp"]),
                                                   " ".join("%.2f" % v for v in res["lever"]), rms, peak))
    print("all | %s | %s | %s" % tuple(" ".join("%.2f" % v for v in tot[k]) for k in ("raw", "comp", "lever")))


if __name__ == "__main__":
    main()
