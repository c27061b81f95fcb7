#!/usr/bin/env python3
"""Reference values for seed 000 (Wheeler et al., pitot-static probe, Sec. IV),
implemented separately from the Rust code with numpy/scipy.

Usage:  python3 testdata/gen/seed000.py    (writes testdata/seed000/pitot.json)

The example with the printed parameters (dt = 0.05 s, V = 45 m/s, gamma = 0.5 deg,
h0 = 200 m, b_t = -40 Pa, b_s = 50 Pa, noise variance 0.297 Pa^2 per sample,
q = 1.389e-7, washout a = 0.003), the per-step system of eq. (15) discretised by
zero-order hold of the held inputs (and, for the residual moments, forward
Euler), and at ~10 steps k: the fault-free residual mean and standard
deviation, the responses to each fault at 1 min, and P^TN, P^FP, P^FN, P^TP
for thresholds 2, 3.5, 5 m, by a vectorised sum over all failure-time pairs
(scipy.special.erfc; each term a small probability computed from its own tail).
Requires numpy, scipy; deterministic; about 20 s.
"""
import json
import os

import numpy as np
from scipy.special import erfc

OUT = os.path.join(os.path.dirname(__file__), "..", "seed000")
C1, C2, C3, C4, P0 = 44331.0, 0.1903, 760.427, 2.0 / 7.0, 101325.0
DT, V, GAMMA, H0 = 0.05, 45.0, np.deg2rad(0.5), 200.0
BT, BS, NOISE_VAR, Q = -40.0, 50.0, 0.297, 1.389e-7


def pressures(h):
    ps = P0 * (1 - h / C1) ** (1 / C2)
    pd = P0 * ((1 + (V / C3) ** 2) ** (1 / C4) - 1)
    return ps + pd, ps


def jacobian(pt, ps):
    x = (pt - ps) / P0 + 1
    dv = C3 * 0.5 / np.sqrt(x ** C4 - 1) * C4 * x ** (C4 - 1) / P0
    dh = -C1 * C2 * (ps / P0) ** (C2 - 1) / P0
    return np.array([[dv, -dv], [0.0, dh]])


def phi(pt, ps):
    return np.array([C3 * np.sqrt((((pt - ps) / P0 + 1) ** C4) - 1), C1 * (1 - (ps / P0) ** C2)])


def model(a, horizon, scheme):
    """Per-step scalars: eta+ = A eta + b.w, r = -eta + [0 1] w, w = u + J (v + f)."""
    A = np.exp(-a * DT) if scheme == "zoh" else 1 - a * DT
    g = -np.expm1(-a * DT) / a if scheme == "zoh" else DT
    row = g * np.array([np.sin(GAMMA), a])
    ks = np.arange(horizon + 1)
    h = H0 + V * np.sin(GAMMA) * ks * DT
    pt, ps = pressures(h)
    J = np.array([jacobian(pt[k], ps[k]) for k in ks])
    U = np.array([phi(pt[k], ps[k]) for k in ks])
    return A, row, J, U


def moments(a, horizon, scheme):
    A, row, J, U = model(a, horizon, scheme)
    eta, P = H0, 0.0
    mean, sd = [], []
    sig = np.sqrt(NOISE_VAR)
    for k in range(horizon + 1):
        mean.append(-eta + U[k][1])
        dv = J[k][1] * sig               # [0 1] J sigma
        bv = (row @ J[k]) * sig
        sd.append(np.sqrt(P + dv @ dv))
        # covariance of eta and r: r = -eta + dv.n ; eta+ = A eta + bv.n + ...
        eta = A * eta + row @ U[k]
        P = A * A * P + bv @ bv
    return np.array(mean), np.array(sd)


def response(a, horizon, channel, start, scheme="zoh"):
    """Residual caused by a bias in one channel switched on at step `start`."""
    A, row, J, _ = model(a, horizon, scheme)
    f = np.array([BT, 0.0]) if channel == 0 else np.array([0.0, BS])
    eta = 0.0
    out = np.zeros(horizon + 1)
    for k in range(start, horizon + 1):
        w = J[k] @ f
        out[k] = -eta + w[1]
        eta = A * eta + row @ w
    return out


def responses_at(a, k):
    """g_i(k, tau) for tau = 1..k, both channels: the response at k to a fault at tau."""
    if k <= 400:
        return (np.array([response(a, k, 0, tau)[k] for tau in range(1, k + 1)]),
                np.array([response(a, k, 1, tau)[k] for tau in range(1, k + 1)]))
    # The system is LTV (the Jacobian drifts slowly as the aircraft climbs), so every
    # failure time is simulated, vectorised over tau by running k steps with a vector state.
    A, row, J, _ = model(a, k, "zoh")
    g = []
    for f in (np.array([BT, 0.0]), np.array([0.0, BS])):
        eta = np.zeros(k)      # one state per tau = 1..k
        out = np.zeros(k)
        for j in range(1, k + 1):
            w = J[j] @ f
            active = np.arange(k) < j   # tau = idx + 1 <= j
            if j == k:
                out = np.where(active, -eta + w[1], 0.0)
            eta = np.where(active, A * eta + row @ w, 0.0)
        g.append(out)
    return g[0], g[1]


def metrics(k, mean, sd, g_t, g_s, eps):
    """Exact sum over (tau_t, tau_s) in ({1..k} U {later})^2 at step k."""
    taus = np.arange(1, k + 1)
    pmf = np.exp((taus - 1) * np.log1p(-Q)) * Q
    surv = np.exp(k * np.log1p(-Q))
    # options: index 0 = healthy, i >= 1 = failed at tau = i
    w_t = np.concatenate([[surv], pmf])
    w_s = w_t.copy()
    o_t = np.concatenate([[0.0], g_t])
    o_s = np.concatenate([[0.0], g_s])
    m = mean + o_t[:, None] + o_s[None, :]
    w = w_t[:, None] * w_s[None, :]
    z = np.sqrt(2) * sd
    out = 0.5 * (erfc((eps - m) / z) + erfc((eps + m) / z))
    inside = np.where(out <= 0.5, 1 - out, 0.5 * (erfc((m - eps) / z) - erfc((m + eps) / z)))
    # careful small side for inside when out > 0.5: P(-eps < X < eps)
    far = out > 0.5
    mm = np.abs(m[far])
    inside[far] = 0.5 * (erfc((mm - eps) / z) - erfc((mm + eps) / z))
    h0 = (slice(0, 1), slice(0, 1))
    tn = float(w[h0][0, 0] * inside[h0][0, 0])
    fp = float(w[h0][0, 0] * out[h0][0, 0])
    mask = np.ones_like(w, dtype=bool)
    mask[0, 0] = False
    return {"p_tn": tn, "p_fp": fp, "p_fn": float((w * inside)[mask].sum()), "p_tp": float((w * out)[mask].sum())}


def main():
    os.makedirs(OUT, exist_ok=True)
    horizon = 24000
    cases = []
    steps = [1, 20, 200, 1200, 1800, 2400, 3600, 4800, 6000]
    a = 0.003
    mean, sd = moments(a, horizon, "zoh")
    mean_e, sd_e = moments(a, horizon, "euler")
    rt = {k: None for k in steps}
    for k in steps:
        # g_i(k, tau) for tau = 1..k: the response at k to a fault at tau.
        g_t, g_s = responses_at(a, k)
        row_ = {"k": k, "mean": mean[k], "sd": sd[k], "mean_euler": mean_e[k], "sd_euler": sd_e[k]}
        for eps in (2.0, 3.5, 5.0):
            row_["eps_%g" % eps] = metrics(k, mean[k], sd[k], g_t, g_s, eps)
        cases.append(row_)
    fig = {}
    for a_ in (0.003, 0.0075):
        for ch, name in ((0, "f_t"), (1, "f_s")):
            r = response(a_, horizon, ch, 1200)
            fig["%s_a%g" % (name, a_)] = [float(r[k]) for k in (1199, 1200, 1201, 2400, 3600, 6000, 9600, 12000, 24000)]
    doc = {"provenance": "testdata/gen/seed000.py: numpy %s, scipy erfc; zero-order hold" % np.__version__,
           "washout": 0.003, "cases": cases,
           "fault_at_1min_response_steps": [1199, 1200, 1201, 2400, 3600, 6000, 9600, 12000, 24000],
           "fault_at_1min_response": fig}
    with open(os.path.join(OUT, "pitot.json"), "w") as fh:
        json.dump(doc, fh, indent=1)


if __name__ == "__main__":
    main()
