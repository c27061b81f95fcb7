#!/usr/bin/env python3
"""High-precision solutions of the filtering Riccati equation
P = A P A' - A P C' (C P C' + R)^-1 C P A' + Q for fdcert-linsys's Kalman solver:
the regular cases of the DAREX benchmark collection (Abels & Benner, 1999; in the
dual, filter form A_f = A', C_f = B') and unstable-A systems with large
steady-state covariances, solved by Newton's method (Hewer) in mpmath at 60
digits from scipy's solution, and scipy's own relative error beside each.

Usage:  python3 testdata/gen/dare.py   (writes testdata/linsys/dare.json)
Needs:  numpy, scipy, mpmath.
"""
import json
import os

import mpmath as mp
import numpy as np
import scipy.linalg as sla

mp.mp.dps = 60
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(os.path.dirname(HERE), "linsys", "dare.json")

# Control-form (A, B, Q, R) of the DAREX examples with R positive definite.
DAREX = {
    "darex-2": (
        [[0.9512, 0.0], [0.0, 0.9048]],
        [[4.877, 4.877], [-1.1895, 3.569]],
        [[0.005, 0.0], [0.0, 0.02]],
        [[1.0 / 3.0, 0.0], [0.0, 3.0]],
    ),
    "darex-5": ([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 2.0], [2.0, 4.0]], [[1.0]]),
    "darex-6": (
        [[0.998, 0.067, 0.0, 0.0], [-0.067, 0.998, 0.0, 0.0], [0.0, 0.0, 0.998, 0.153], [0.0, 0.0, -0.153, 0.998]],
        [[0.0033, 0.02], [0.1, -0.0007], [0.04, 0.0073], [-0.0028, 0.1]],
        [[1.87, 0.0, 0.0, -0.244], [0.0, 0.744, 0.205, 0.0], [0.0, 0.205, 0.589, 0.0], [-0.244, 0.0, 0.0, 1.048]],
        [[1.0, 0.0], [0.0, 1.0]],
    ),
    "darex-1": ([[4.0, 3.0], [-4.5, -3.5]], [[1.0], [-1.0]], [[9.0, 6.0], [6.0, 4.0]], [[1.0]]),
}

# Filter-form (A, C, Q, R): unstable A, weak measurements, large P.
UNSTABLE = {
    "unstable-weak-sensor": (
        [[1.2, 0.5, 0.0], [0.0, 1.05, 0.3], [0.0, 0.0, 0.7]],
        [[1e-3, 0.0, 0.0]],
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        [[1e-4]],
    ),
    "unstable-very-weak-sensor": (
        [[1.02, 1.0], [0.0, 1.01]],
        [[1e-4, 0.0]],
        [[1.0, 0.0], [0.0, 1.0]],
        [[1.0]],
    ),
    "unstable-large-q": (
        [[1.5, 1.0], [0.0, 0.98]],
        [[1.0, 0.0]],
        [[1e6, 0.0], [0.0, 1.0]],
        [[1e-2]],
    ),
}


def mpm(a):
    return mp.matrix([[mp.mpf(x) for x in row] for row in a])


def dlyap_mp(f, q):
    """X = F X F' + Q by the Kronecker form (n <= 4)."""
    n = f.rows
    m = mp.zeros(n * n, n * n)
    for i in range(n):
        for j in range(n):
            for k in range(n):
                for l in range(n):
                    m[i * n + j, k * n + l] = (1 if (i == k and j == l) else 0) - f[i, k] * f[j, l]
    rhs = mp.matrix([q[i, j] for i in range(n) for j in range(n)])
    x = mp.lu_solve(m, rhs)
    return mp.matrix([[x[i * n + j] for j in range(n)] for i in range(n)])


def defect(a, c, q, r, p):
    innov = c * p * c.T + r
    gain = a * p * c.T * innov ** -1
    return a * p * a.T + q - gain * (c * p * a.T) - p, a - gain * c


def newton(a, c, q, r, p0):
    p = mpm(p0)
    a, c, q, r = mpm(a), mpm(c), mpm(q), mpm(r)
    for _ in range(60):
        d, f = defect(a, c, q, r, p)
        delta = dlyap_mp(f, d)
        p = p + delta
        p = (p + p.T) / 2
        if mp.mnorm(delta, 1) <= mp.mpf(10) ** -55 * mp.mnorm(p, 1):
            break
    d, _ = defect(a, c, q, r, p)
    assert mp.mnorm(d, 1) <= mp.mpf(10) ** -45 * mp.mnorm(p, 1), "Newton did not converge"
    return p


def case(name, a, c, q, r):
    a_, c_, q_, r_ = map(np.array, (a, c, q, r))
    ps = sla.solve_discrete_are(a_.T, c_.T, q_, r_)
    p = newton(a, c, q, r, ps)
    pf = np.array([[float(p[i, j]) for j in range(p.cols)] for i in range(p.rows)])
    scipy_err = float(np.max(np.abs(ps - pf)) / np.max(np.abs(pf)))
    return {"name": name, "a": a, "c": c, "q": q, "r": r, "p": pf.tolist(), "scipy_relative_error": scipy_err}


def main():
    cases = []
    for name, (a, b, q, r) in DAREX.items():
        cases.append(case(name, np.array(a).T.tolist(), np.array(b).T.tolist(), q, r))
    for name, (a, c, q, r) in UNSTABLE.items():
        cases.append(case(name, a, c, q, r))
    doc = {
        "provenance": "testdata/gen/dare.py: Newton (Hewer) in mpmath at 60 digits from scipy.linalg."
        "solve_discrete_are's solution; filter form P = A P A' - A P C' (C P C' + R)^-1 C P A' + Q",
        "cases": cases,
    }
    with open(OUT, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    for cs in cases:
        print(cs["name"], "scipy relative error", cs["scipy_relative_error"], "max P", np.max(np.abs(cs["p"])))


if __name__ == "__main__":
    main()
