#!/usr/bin/env python3
"""Reference values for fdcert-reliability: seed 002 eqs. (14), (16), (A1), (A2)
evaluated independently with mpmath at 30 digits on small windows.

Usage:  python3 testdata/gen/reliability.py    (writes testdata/reliability/duplex.json)

Inputs are exact doubles; each reference is [hi, lo] with hi + lo the mpmath
value.  The pmfs are random (Dirichlet-like, normalised in mpmath and rounded
to doubles), geometric with the paper's q = 2.78e-9, and discrete Weibull.
Requires mpmath (tested with 1.3.0); deterministic (random.Random(SEED)).
"""
import json
import os
import random

import mpmath as mp

SEED = 2002
mp.mp.dps = 30
OUT = os.path.join(os.path.dirname(__file__), "..", "reliability")


def pair(v):
    hi = float(v)
    return [hi, float(v - mp.mpf(hi))]


def random_pmf(rng, n, tail_weight):
    w = [mp.mpf(rng.random()) ** 3 for _ in range(n)] + [mp.mpf(tail_weight)]
    s = sum(w)
    return [float(x / s) for x in w]


def geometric_pmf(q, n):
    q = mp.mpf(q)
    return [(1 - q) ** (k - 1) * q for k in range(1, n + 1)] + [(1 - q) ** n]


def weibull_pmf(q, beta, n):
    q, beta = mp.mpf(q), mp.mpf(beta)
    S = lambda k: (1 - q) ** (mp.mpf(k) ** beta)
    return [S(k - 1) - S(k) for k in range(1, n + 1)] + [S(n)]


def terms(p1, p2, fa, missed):
    """Eqs. (14) and (16) for independent failure times."""
    n = len(missed)
    p1 = [mp.mpf(x) for x in p1]
    p2 = [mp.mpf(x) for x in p2]
    fa = mp.mpf(fa)
    missed = [mp.mpf(x) for x in missed]
    q2 = sum(p2[:n])
    m = sum(missed[k] * p1[k] for k in range(n))
    f = fa * p1[n] * q2
    de = sum((1 - missed[k]) * p1[k] for k in range(n)) * q2
    both = sum(p1[:n]) * q2
    miss_ok = m * p2[n]
    return {"missed_detection": m, "false_alarm": f, "detected_or_early": de,
            "both_fail": both, "false_alarm_backup_fails": f, "missed_backup_healthy": miss_ok,
            "p_system": m + f + de}


def correlated(joint, fa, missed):
    """Eqs. (A1) and (A2): joint[j][k] = P[T1 = j+1, T2 = k+1]."""
    n = len(missed)
    J = [[mp.mpf(x) for x in row] for row in joint]
    fa = mp.mpf(fa)
    missed = [mp.mpf(x) for x in missed]
    p1 = [sum(row) for row in J]
    p1_b = [sum(row[:n]) for row in J]  # P[T1 = j, T2 <= N]
    a1_m = sum(missed[k] * p1[k] for k in range(n))
    a1_f = fa * p1_b[n]
    a1_de = sum((1 - missed[k]) * p1_b[k] for k in range(n))
    a2_both = sum(p1_b[:n])
    a2_miss = sum(missed[k] * J[k][n] for k in range(n))
    return {"missed_detection": a1_m, "false_alarm": a1_f, "detected_or_early": a1_de,
            "both_fail": a2_both, "false_alarm_backup_fails": a1_f, "missed_backup_healthy": a2_miss,
            "p_system": a1_m + a1_f + a1_de, "p_system_a2": a2_both + a1_f + a2_miss}


def iid_missed(p_f, p_d, n0, n):
    p_f, p_d = mp.mpf(p_f), mp.mpf(p_d)
    return [(1 - p_f) ** (k - 1) * (1 - p_d) ** n0 for k in range(1, n + 1)]


def main():
    rng = random.Random(SEED)
    cases = []
    n = 50
    # 1. Random pmfs, tabulated FDI metrics.
    for i in range(6):
        p1 = random_pmf(rng, n, rng.choice([1, 10, 1000]))
        p2 = random_pmf(rng, n, rng.choice([1, 10, 1000]))
        fa = rng.random() * rng.choice([1, 1e-3, 1e-9])
        missed = [rng.random() * rng.choice([1, 1e-2]) for _ in range(n)]
        t = terms(p1, p2, fa, missed)
        cases.append({"kind": "pmf", "primary": p1, "backup": p2, "fdi_false_alarm": fa, "missed": missed,
                      **{k: pair(v) for k, v in t.items()}})
    # 2. Geometric (the paper's q) and discrete Weibull laws with IID decisions.
    for q1, q2, p_f, p_d, n0 in [(2.7777777777777778e-9, 2.7777777777777778e-9, 4.9e-7, 0.063, 20),
                                 (1e-3, 2e-3, 1e-2, 0.3, 3), (2e-4, 2e-4, 1e-12, 1e-3, 5)]:
        # Exact mpmath pmfs: the Rust side evaluates the law, not a rounded table.
        g1, g2 = geometric_pmf(q1, n), geometric_pmf(q2, n)
        t = terms(g1, g2, 1 - (1 - mp.mpf(p_f)) ** n, iid_missed(p_f, p_d, n0, n))
        cases.append({"kind": "geometric_iid", "q1": q1, "q2": q2, "p_f": p_f, "p_d": p_d, "n0": n0, "n": n,
                      **{k: pair(v) for k, v in t.items()}})
    for q, beta in [(1e-3, 1.5), (5e-3, 0.7)]:
        w = weibull_pmf(q, beta, n)
        t = terms(w, w, 1 - (1 - mp.mpf(1e-4)) ** n, iid_missed(1e-4, 0.2, 4, n))
        cases.append({"kind": "weibull_iid", "q": q, "beta": beta, "p_f": 1e-4, "p_d": 0.2, "n0": 4, "n": n,
                      **{k: pair(v) for k, v in t.items()}})
    # 3. Correlated failure times: a random joint pmf on (N+1)^2 cells.
    nc = 12
    for i in range(3):
        flat = random_pmf(rng, (nc + 1) ** 2 - 1, rng.choice([1, 100]))
        joint = [flat[j * (nc + 1):(j + 1) * (nc + 1)] for j in range(nc + 1)]
        fa = rng.random() * 1e-2
        missed = [rng.random() for _ in range(nc)]
        t = correlated(joint, fa, missed)
        cases.append({"kind": "correlated", "joint": flat, "fdi_false_alarm": fa, "missed": missed,
                      **{k: pair(v) for k, v in t.items()}})
    os.makedirs(OUT, exist_ok=True)
    doc = {"provenance": {"script": "testdata/gen/reliability.py", "tool": "mpmath %s" % mp.__version__,
                          "digits": mp.mp.dps, "seed": SEED,
                          "format": "inputs are exact doubles; references are [hi, lo] pairs"},
           "cases": cases}
    with open(os.path.join(OUT, "duplex.json"), "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
