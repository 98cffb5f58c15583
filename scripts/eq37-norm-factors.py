#!/usr/bin/env python3
"""Noise-free eq. 3.7 spread per unit fault, for the 5 mains on the Class I cone (eq. 2.46).

docs/isolation.md, reading 1: the largest spread of the triad estimates w_T (eq. 3.5) for a unit
fault in sensor k, over the pairs where one triad contains k (one_contains_k) or both do
(both_contain_k), measured with the norm or with the largest component ("|.|" read as MATLAB's
max(abs(...))). The cone is ours (class_i_cone in core/src/geometry.cpp): about z, sensor 1 at
azimuth 0. Standard library only; an analysis aid, not part of the build.
    python3 scripts/eq37-norm-factors.py [PHI_DEG_S]   (default 5e-4, table 4.7)
"""
import itertools
import math
import sys


def inverse3(m):
    (a, b, c), (d, e, f), (g, h, i) = m
    cof = [[e * i - f * h, -(d * i - f * g), d * h - e * g],
           [-(b * i - c * h), a * i - c * g, -(a * h - b * g)],
           [b * f - c * e, -(a * f - c * d), a * e - b * d]]
    det = a * cof[0][0] + b * cof[0][1] + c * cof[0][2]
    return [[cof[col][row] / det for col in range(3)] for row in range(3)]


def main():
    phi = float(sys.argv[1]) if len(sys.argv) > 1 else 5e-4
    alpha = math.atan(math.sqrt(2.0))
    h = [[math.sin(alpha) * math.cos(2 * math.pi * i / 5), math.sin(alpha) * math.sin(2 * math.pi * i / 5),
          math.cos(alpha)] for i in range(5)]
    norms = {"norm": lambda v: math.sqrt(sum(x * x for x in v)), "largest component": lambda v: max(abs(x) for x in v)}
    triads = list(itertools.combinations(range(5), 3))
    print(f"phi = {phi:g} deg/s; spread per unit fault, and the noise-free threshold phi / spread (deg/s)")
    for k in range(5):
        # error of each triad's estimate for a unit fault in sensor k (zero when k is not in it)
        err = {}
        for t in triads:
            inv = inverse3([h[s] for s in t])
            err[t] = [inv[r][t.index(k)] for r in range(3)] if k in t else [0.0, 0.0, 0.0]
        with_k = [t for t in triads if k in t]
        without_k = [t for t in triads if k not in t]
        cells = []
        for name, n in norms.items():
            spread = lambda us, vs: max(n([a - b for a, b in zip(err[u], err[v])]) for u in us for v in vs)
            one, both = spread(with_k, without_k), spread(with_k, with_k)
            cells.append(f"{name}: one_contains_k {one:.4f} ({phi / one:.4g}), both_contain_k {both:.4f} ({phi / both:.4g})")
        print(f"sensor {k + 1}: " + "; ".join(cells))


if __name__ == "__main__":
    main()
