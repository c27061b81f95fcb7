#!/usr/bin/env python3
"""Reference values for seed 001 (Hu & Seiler, worst-case false alarm analysis):
the aileron example of Sec. V and the third-order and exact AR(1) quantities.

Usage:  python3 testdata/gen/seed001.py    (writes testdata/seed001/*.json)

aileron.json: the interconnection M of the paper's reading (gust at the plant
input ahead of the uncertain gain, fdcert::examples::aileron) built here from the
printed parameters, independently of the Rust code; at several δ the residual
autocovariances β0, β1, β2 from the Lyapunov equation solved as a linear system
in mpmath (40 digits), P1 = erfc(t/√2), Sidak 1 - (1 - P1)^N, and the extended
bound 1 - (Q2/Q1)^(N-2) Q2 with 1 - Q2/Q1 from a tanh-sinh integral of a
positive integrand (no cancellation); also the third-order bound at two δ, and
the extended bound at δ = 1 for thresholds 40 to 60.

ar1.json: the exact N-frame false alarm probability of a unit-variance AR(1)
residual, by a dense composite Gauss-Legendre Nyström iteration (numpy, 20
nodes per panel of width sqrt(1 - ρ²), checked against panels half as wide,
every frame summed, no settling shortcut and no mass correction), a different
discretisation from the Rust code's banded, mass-conserving Kronrod panels; and P(|X1|,|X2| <= t, |X3| > t) in mpmath for
general (ρ1, ρ2).

Each reference is [hi, lo] with hi + lo the mpmath value (AR(1): [value, 0]).
Requires mpmath 1.3, numpy; deterministic.  About 2 minutes on 2 cores.
"""
import json
import os
from multiprocessing import Pool

import mpmath as mp
import numpy as np

mp.mp.dps = 40
OUT = os.path.join(os.path.dirname(__file__), "..", "seed001")
N = 360000
T = 45


def pair(v):
    hi = float(v)
    return [hi, float(v - mp.mpf(hi))]


def aileron_m():
    """(A, B, C, D) of M with inputs [w_delta, n1, n2], outputs [z, r] (mpf)."""
    a, g, K, Wu = mp.mpf("0.9878"), mp.mpf("-0.0161"), mp.mpf(-5), mp.mpf("0.1")
    aw, gw, e = mp.mpf("0.995"), mp.mpf("0.5"), mp.sqrt(mp.mpf("1.3"))
    # y = g xg + n2;  u = -K y;  p = u + w (plant input ahead of the gain), w = gw xw
    # xg+ = a xg + p + w_delta; xm+ = a xm + u; xw+ = aw xw + e n1; z = Wu p; r = y - g xm
    A = mp.matrix([[a - K * g, 0, gw], [-K * g, a, 0], [0, 0, aw]])
    B = mp.matrix([[1, 0, -K], [0, 0, -K], [0, e, 0]])
    C = mp.matrix([[Wu * (-K * g), 0, Wu * gw], [g, -g, 0]])
    D = mp.matrix([[0, 0, Wu * (-K)], [0, 0, 1]])
    return A, B, C, D


def lft(delta):
    A, B, C, D = aileron_m()
    d = mp.mpf(delta)
    e = 1 / (1 - d * D[0, 0])
    wx = [e * d * C[0, j] for j in range(3)]
    wn = [e * d * D[0, j] for j in (1, 2)]
    Acl = mp.matrix(3, 3)
    Bcl = mp.matrix(3, 2)
    for i in range(3):
        for j in range(3):
            Acl[i, j] = A[i, j] + B[i, 0] * wx[j]
        for j in range(2):
            Bcl[i, j] = B[i, j + 1] + B[i, 0] * wn[j]
    Ccl = [C[1, j] + D[1, 0] * wx[j] for j in range(3)]
    Dcl = [D[1, j + 1] + D[1, 0] * wn[j] for j in range(2)]
    return Acl, Bcl, Ccl, Dcl


def autocov(delta, lags=2):
    A, B, C, Dv = lft(delta)
    n = 3
    Q = B * B.T
    # vec(X) = (I - A ⊗ A)^{-1} vec(Q)
    M = mp.matrix(n * n, n * n)
    for i in range(n):
        for j in range(n):
            for k in range(n):
                for l in range(n):
                    M[i * n + j, k * n + l] = (1 if (i == k and j == l) else 0) - A[i, k] * A[j, l]
    q = mp.matrix([Q[i, j] for i in range(n) for j in range(n)])
    x = mp.lu_solve(M, q)
    X = mp.matrix(n, n)
    for i in range(n):
        for j in range(n):
            X[i, j] = x[i * n + j]
    c = mp.matrix([C])
    d = mp.matrix([Dv])
    out = [(c * X * c.T)[0, 0] + (d * d.T)[0, 0]]
    g = A * X * c.T + B * d.T
    for _ in range(lags):
        out.append((c * g)[0, 0])
        g = A * g
    return out


def phi(x):
    return mp.exp(-x * x / 2) / mp.sqrt(2 * mp.pi)


def p_out(t, m, s):
    return (mp.erfc((t - m) / (s * mp.sqrt(2))) + mp.erfc((t + m) / (s * mp.sqrt(2)))) / 2


def box_escape(t, rho):
    """P(|X| <= t, |Y| > t), a positive integral."""
    s = mp.sqrt(1 - rho * rho)
    pts = sorted(set([-t, t] + [x for x in (t - k * s / rho for k in (0.5, 2, 8)) if -t < x < t] + [0]))
    return mp.quad(lambda x: phi(x) * p_out(t, rho * x, s), pts)


def box3_escape(t, r1, r2):
    """P(|X1| <= t, |X2| <= t, |X3| > t): condition on X2, then on X1."""
    s2 = 1 - r1 * r1
    s = mp.sqrt(s2)
    c = (r2 - r1 * r1) / s2
    sd3 = s * mp.sqrt(1 - c * c)

    def inner(x):
        m = r1 * x
        lo, hi = (-t - m) / s, (t - m) / s
        pts = [lo] + [p for p in (-8, -2, 0, 2, 8) if lo < p < hi] + [hi]
        if c != 0:
            pts += [u for u in ((t - m) / (c * s), (-t - m) / (c * s)) if lo < u < hi]
        pts = sorted(set(pts))
        return mp.quad(lambda u: phi(u) * p_out(t, m + c * s * u, sd3), pts)

    pts = sorted(set([0, t] + [x for x in (t - k * s / abs(r1) for k in (0.5, 1, 2, 4, 8)) if 0 < x < t]))
    return 2 * mp.quad(lambda x: phi(x) * inner(x), pts)


def bounds(delta):
    b0, b1, b2 = autocov(delta)
    t = mp.mpf(T) / mp.sqrt(b0)
    rho = b1 / b0
    p1 = mp.erfc(t / mp.sqrt(2))
    q1 = 1 - p1
    sidak = -mp.expm1(N * mp.log1p(-p1))
    e2 = box_escape(t, rho)
    not_q2 = p1 + e2
    ext = -mp.expm1((N - 2) * mp.log1p(-e2 / q1) + mp.log1p(-not_q2))
    row = {"delta": float(delta), "beta0": pair(b0), "beta1": pair(b1), "beta2": pair(b2),
           "p1": pair(p1), "sidak": pair(sidak), "extended_sidak": pair(ext)}
    if delta in (1.0, -0.5):
        mp.mp.dps = 20
        e3 = box3_escape(t, rho, b2 / b0)
        mp.mp.dps = 40
        q2 = 1 - not_q2
        third = -mp.expm1((N - 3) * mp.log1p(-e3 / q2) + mp.log1p(-(not_q2 + e3)))
        row["third_order"] = pair(third)
    return row


def threshold_case(T_):
    """The extended bound at δ = 1 for another threshold."""
    b0, b1, _ = autocov(1.0)
    t = mp.mpf(T_) / mp.sqrt(b0)
    p1 = mp.erfc(t / mp.sqrt(2))
    e2 = box_escape(t, b1 / b0)
    ext = -mp.expm1((N - 2) * mp.log1p(-e2 / (1 - p1)) + mp.log1p(-(p1 + e2)))
    return {"threshold": T_, "extended_sidak": pair(ext)}


def box3_case(args):
    t, r1, r2 = args
    mp.mp.dps = 20
    v = box3_escape(mp.mpf(t), mp.mpf(r1), mp.mpf(r2))
    return {"t": t, "rho1": r1, "rho2": r2, "value": pair(v)}


def ar1_sum(rho, t, n, width_over_s):
    """Composite 20-point Gauss-Legendre Nyström, dense kernel, every frame's
    first-alarm probability summed (no shortcut).  A single high-order rule
    over [-t, t] is not used: its weights are not accurate enough locally at
    the ~1000 nodes a narrow kernel needs, and the error accumulates over frames."""
    from scipy.special import erfc, roots_legendre
    s = np.sqrt(1 - rho * rho)
    panels = int(np.ceil(2 * t / (min(s, 1.0) * width_over_s)))
    g, gw = roots_legendre(20)
    edges = np.linspace(-t, t, panels + 1)
    x = np.concatenate([(a + b) / 2 + (b - a) / 2 * g for a, b in zip(edges[:-1], edges[1:])])
    w = np.concatenate([(b - a) / 2 * gw for a, b in zip(edges[:-1], edges[1:])])
    pdf = lambda z: np.exp(-z * z / 2) / np.sqrt(2 * np.pi)
    K = pdf((x[:, None] - rho * x[None, :]) / s) / s * w[None, :]   # to x_i from x_j
    exit_ = 0.5 * (erfc((t - rho * x) / (s * np.sqrt(2))) + erfc((t + rho * x) / (s * np.sqrt(2))))
    f = pdf(x)
    total = float(erfc(t / np.sqrt(2)))
    for _ in range(1, n):
        total += float(np.dot(f * w, exit_))
        f = K @ f
    return total


def ar1_exact(args):
    rho, t, n = args
    v = ar1_sum(rho, t, n, 1.0)
    check = ar1_sum(rho, t, n, 0.5)
    assert abs(v / check - 1) < 1e-11, (args, v, check)
    return {"rho": rho, "t": t, "n": n, "value": [v, 0.0]}


def main():
    os.makedirs(OUT, exist_ok=True)
    deltas = [-1.0, -0.5, 0.0, 0.37, 0.9, 1.0]
    ar1_cases = [(0.9, 3.6, 100), (0.5, 3.0, 200), (0.976, 6.5, 3000), (-0.8, 4.0, 500), (0.99, 4.5, 6000),
                 (0.0, 3.0, 50)]
    box3_cases = [(3.0, 0.9, 0.7), (5.0, 0.97, 0.93), (7.0, 0.976, 0.955), (2.0, -0.5, 0.1), (4.0, 0.6, 0.5),
                  (6.9, 0.976, 0.9526)]
    with Pool(2) as pool:
        ail = pool.map(bounds, deltas)
        thr = pool.map(threshold_case, [40, 45, 50, 55, 60])
        b3 = pool.map(box3_case, box3_cases)
        ar = pool.map(ar1_exact, ar1_cases)
    prov = ("testdata/gen/seed001.py: mpmath %s at 40 digits (box3 at 20); numpy %s for the AR(1) iteration"
            % (mp.__version__, np.__version__))
    with open(os.path.join(OUT, "aileron.json"), "w") as fh:
        json.dump({"provenance": prov, "reading": "gust at the plant input ahead of the uncertain gain",
                   "threshold": T, "frames": N, "cases": ail,
                   "delta_one_thresholds": thr}, fh, indent=1)
    with open(os.path.join(OUT, "ar1.json"), "w") as fh:
        json.dump({"provenance": prov, "box3_escape": b3, "ar1_false_alarm": ar}, fh, indent=1)


if __name__ == "__main__":
    main()
