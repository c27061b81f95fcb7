#!/usr/bin/env python3
"""Reference values for fdcert-parity (seed 003 Sec. 4, Appendix C DESIGN/PARCEV),
from an independent numpy/scipy implementation, on the F-100 model of Table 4-1
with a FIXED ensemble drawn here by numpy and committed with the results, so
the Rust tests need no random generator to match.

Usage:  python3 testdata/gen/parity.py      (writes testdata/seed003/parity_reference.json)

Independence from the Rust code:
- window covariances are built from the joint covariance of
  [x(k-p); u(k-p..k+lag); v(k-p..k+lag)] and two linear maps (the Rust code
  uses lag covariances of z = [y; u]); the lag-0 ACF is also checked against
  DESIGN's literal eq. (C-7) M Cx M' + Gamma Cu Gamma' + R_p;
- the state covariance comes from scipy.linalg.solve_discrete_lyapunov;
- null spaces from scipy.linalg.null_space (compared as projectors);
- the generalized eigenproblem from scipy.linalg.eigh(C_F, C_N);
- distances from slogdet / solve.
"""
import json
import os

import numpy as np
import scipy.linalg as sla

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MODEL = json.load(open(os.path.join(ROOT, "testdata", "f100", "model.json")))
NS, NC, NO = 4, 5, 5
# DESIGN's Fig. C-2 noise with R(1) read as 1.94E-06 (docs/papers/seed003.md R1), and BFM.
Q = [5.343e-4, 1e-8, 1e-8, 1e-8, 1e-8]
R = [1.94e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.92e-6]
BFM = [5.0e-3, 3.3333333e-3, 5.4545455e-3, 2.3076923e-2, 5.0e-3]
L = 5
SEED = 20261213


def nominal():
    return tuple(np.array(MODEL[k]) for k in "abcd")


def deltas():
    return tuple(np.array(MODEL["del_" + k]) for k in "abcd")


def window_matrices(a, b, c, d, p):
    m = np.vstack([c @ np.linalg.matrix_power(a, i) for i in range(p + 1)])
    g = np.zeros(((p + 1) * NO, (p + 1) * NC))
    for i in range(p + 1):
        for j in range(p + 1):
            blk = d if i == j else (c @ np.linalg.matrix_power(a, i - j - 1) @ b if i > j else np.zeros((NO, NC)))
            g[i * NO:(i + 1) * NO, j * NC:(j + 1) * NC] = blk
    return m, g


def mbar(model, p):
    m, g = window_matrices(*model, p)
    top = np.hstack([m, g])
    bot = np.hstack([np.zeros(((p + 1) * NC, NS)), np.eye((p + 1) * NC)])
    return np.vstack([top, bot])


def window_map(model, p, start, horizon):
    """Z(k+start) as a linear map of the joint vector
    [x(k-p); u(k-p) .. u(k-p+horizon-1); v(k-p) .. v(k-p+horizon-1)]."""
    a, b, c, d = model
    n_joint = NS + horizon * (NC + NO)
    rows = []
    # state at time k-p+s as a map of the joint vector
    def state(s):
        out = np.zeros((NS, n_joint))
        out[:, :NS] = np.linalg.matrix_power(a, s)
        for i in range(s):
            out[:, NS + i * NC:NS + (i + 1) * NC] = np.linalg.matrix_power(a, s - 1 - i) @ b
        return out
    def u(s):
        out = np.zeros((NC, n_joint))
        out[:, NS + s * NC:NS + (s + 1) * NC] = np.eye(NC)
        return out
    def v(s):
        out = np.zeros((NO, n_joint))
        off = NS + horizon * NC
        out[:, off + s * NO:off + (s + 1) * NO] = np.eye(NO)
        return out
    ys = [c @ state(start + i) + d @ u(start + i) + v(start + i) for i in range(p + 1)]
    us = [u(start + i) for i in range(p + 1)]
    return np.vstack(ys + us)


def window_lag_covariance(model, p, lag):
    a, b, c, d = model
    horizon = p + 1 + lag
    cx = sla.solve_discrete_lyapunov(a, b @ np.diag(Q) @ b.T)
    joint = sla.block_diag(cx, *([np.diag(Q)] * horizon), *([np.diag(R)] * horizon))
    z0 = window_map(model, p, 0, horizon)
    zl = window_map(model, p, lag, horizon)
    return zl @ joint @ z0.T


def literal_acf_c7(model, p):
    a, b, c, d = model
    m, g = window_matrices(*model, p)
    cx = sla.solve_discrete_lyapunov(a, b @ np.diag(Q) @ b.T)
    cu = np.kron(np.eye(p + 1), np.diag(Q))
    rp = np.kron(np.eye(p + 1), np.diag(R))
    cy = m @ cx @ m.T + g @ cu @ g.T + rp
    cyu = g @ cu
    return np.block([[cy, cyu], [cyu.T, cu]])


def bias_direction(p, j):
    b = np.zeros((p + 1) * (NO + NC))
    for k in range(p + 1):
        b[k * NO + j] = 1.0
    return b


def gaussian_distances(m1, s1, m2, s2):
    d = m1 - m2
    t = len(m1)
    def kl(mf, sf, mn, sn):
        _, ldf = np.linalg.slogdet(sf)
        _, ldn = np.linalg.slogdet(sn)
        dd = mf - mn
        return 0.5 * (ldn - ldf + np.trace(np.linalg.solve(sn, sf)) - t + dd @ np.linalg.solve(sn, dd))
    sbar = 0.5 * (s1 + s2)
    _, lb = np.linalg.slogdet(sbar)
    _, l1 = np.linalg.slogdet(s1)
    _, l2 = np.linalg.slogdet(s2)
    b = d @ np.linalg.solve(sbar, d) / 8 + 0.5 * (lb - 0.5 * (l1 + l2))
    return kl(m1, s1, m2, s2), kl(m1, s1, m2, s2) + kl(m2, s2, m1, s1), b


def main():
    rng = np.random.default_rng(SEED)
    a0, b0, c0, d0 = nominal()
    da, db, dc, dd = deltas()
    models = []
    for _ in range(L):
        models.append(tuple(m + s * rng.standard_normal(m.shape) for m, s in ((a0, da), (b0, db), (c0, dc), (d0, dd))))
    out = {
        "provenance": {
            "generator": "testdata/gen/parity.py",
            "numpy": np.__version__,
            "scipy": __import__("scipy").__version__,
            "model": "testdata/f100/model.json (seed 003 Table 4-1)",
            "noise": "Fig. C-2 Q, R with R(1) = 1.94E-06 (docs/papers/seed003.md R1), BFM of Fig. C-2",
            "ensemble": f"{L} models drawn by numpy default_rng({SEED}) from eq. (C-2); committed below",
        },
        "q": Q, "r": R, "bfm": BFM,
        "models": [{k: m.tolist() for k, m in zip("abcd", mod)} for mod in models],
        "orders": [],
    }
    weights = np.full(L, 1.0 / L)
    nominal_model = (a0, b0, c0, d0)
    for p in (0, 1):
        c0_ns = sum(w * mbar(m, p) @ mbar(m, p).T for w, m in zip(weights, models))
        acf = sum(w * window_lag_covariance(m, p, 0) for w, m in zip(weights, models))
        acf_c7 = sum(w * literal_acf_c7(m, p) for w, m in zip(weights, models))
        assert np.max(np.abs(acf - acf_c7)) < 1e-12 * np.max(np.abs(acf)), "two ACF routes disagree"
        lag1 = sum(w * window_lag_covariance(m, p, 1) for w, m in zip(weights, models))
        null = sla.null_space(mbar(nominal_model, p).T)
        evals = np.linalg.eigvalsh(c0_ns)
        detection = []
        for j in range(NO):
            b = bias_direction(p, j)
            w = np.linalg.solve(c0_ns, b)
            w /= np.linalg.norm(w)
            sd = np.sqrt(w @ acf @ w)
            sens = [sum(w[k * NO + i] for k in range(p + 1)) for i in range(NO)]
            detection.append({"w": w.tolist(), "metric": float(w @ c0_ns @ w),
                              "snr": [s * bf / sd for s, bf in zip(sens, BFM)]})
        out["orders"].append({
            "p": p,
            "c0_null_space": c0_ns.tolist(),
            "c0_eigenvalues": evals.tolist(),
            "acf": acf.tolist(),
            "window_lag1_covariance": lag1.tolist(),
            "parity_space_projector": (null @ null.T).tolist(),
            "parity_space_dim": int(null.shape[1]),
            "robust_detection": detection,
        })
    # PARCEV on the five p = 0 robust-detection checks.
    p0 = out["orders"][0]
    W = np.array([d["w"] for d in p0["robust_detection"]])
    acf0 = np.array(p0["acf"])
    cv = W @ acf0 @ W.T
    sens = np.array([[W[i, j] for j in range(NO)] for i in range(len(W))])
    hyps = list(range(-NO, NO + 1))
    means = [np.zeros(len(W)) if h == 0 else np.sign(h) * BFM[abs(h) - 1] * sens[:, abs(h) - 1] for h in hyps]
    bmat = [[float(gaussian_distances(mi, cv, mj, cv)[2]) for mj in means] for mi in means]
    out["parcev_p0"] = {"hypotheses": hyps, "cv": cv.tolist(), "b": bmat}
    # Residual lag covariances of those checks and the windowed statistic B10(q) (eq. 5-17 corrected).
    lags = [W @ sum(w * window_lag_covariance(m, 0, lag) for w, m in zip(weights, models)) @ W.T for lag in range(6)]
    vbar = BFM[0] * sens[:, 0]
    b10 = []
    for q in range(6):
        s = sum(lags[a - b] if a >= b else lags[b - a].T for a in range(q + 1) for b in range(q + 1))
        b10.append(float((q + 1) ** 2 * vbar @ np.linalg.solve(s, vbar) / 8))
    out["windowed_sensor1"] = {"lags": [x.tolist() for x in lags], "mean": vbar.tolist(), "b10": b10}
    # Distances and covariance separation on random Gaussians (dimension 4).
    g = np.random.default_rng(7)
    cases = []
    for _ in range(4):
        m1, m2 = g.standard_normal(4), g.standard_normal(4)
        x1, x2 = g.standard_normal((4, 4)), g.standard_normal((4, 4))
        s1, s2 = x1 @ x1.T + 0.5 * np.eye(4), x2 @ x2.T + 0.5 * np.eye(4)
        i, j, b = gaussian_distances(m1, s1, m2, s2)
        lam, vec = sla.eigh(s2, s1)  # C_F = s2, C_N = s1
        order_jb = np.argsort(-(lam + 1 / lam))
        order_i = np.argsort(-(lam - np.log(lam)))
        sep = {}
        for name, order in (("jb", order_jb), ("i", order_i)):
            kept = lam[order[:2]]
            gm = vec[:, order[:2]] / np.linalg.norm(vec[:, order[:2]], axis=0)
            # the distances of the projected Gaussians, by the general formulas
            pi, pj, pb = gaussian_distances(np.zeros(2), gm.T @ s2 @ gm, np.zeros(2), gm.T @ s1 @ gm)
            sep[name] = {"eigenvalues": kept.tolist(), "i": float(pi), "j": float(pj), "b": float(pb)}
        cases.append({"m1": m1.tolist(), "s1": s1.tolist(), "m2": m2.tolist(), "s2": s2.tolist(),
                      "i12": float(i), "j": float(j), "b": float(b), "separation_t2": sep})
    out["gaussian_cases"] = cases
    path = os.path.join(ROOT, "testdata", "seed003", "parity_reference.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
