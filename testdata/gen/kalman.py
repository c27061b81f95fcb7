#!/usr/bin/env python3
"""Reference values for fdcert-parity's Kalman-filter evaluation (seed 003 Sec. 5.2,
program KFRES), from an independent numpy/scipy implementation on the F-100 model
with Table 5-2's gain and the ensemble committed in testdata/seed003/parity_reference.json.

Usage:  python3 testdata/gen/kalman.py     (writes testdata/seed003/kalman_reference.json)

Independence: the truth model and the filter are written as one generic state-space
system with inputs [u; n] and output v (numpy), its state covariance from
scipy.linalg.solve_discrete_lyapunov, lag covariances from the generic formula
C F^i X C' + C F^(i-1) Bw W Dw'; the steady mean from a dense solve; the Riccati gain
from scipy.linalg.solve_discrete_are; distances from slogdet/solve.
"""
import json
import os

import numpy as np
import scipy.linalg as sla

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MODEL = json.load(open(os.path.join(ROOT, "testdata", "f100", "model.json")))
ENSEMBLE = json.load(open(os.path.join(ROOT, "testdata", "seed003", "parity_reference.json")))["models"]
K = np.array([[1.487e-1, 2.183e-1, 7.458e-2, 1.428e-1, -2.716e-1],
              [7.242e-2, 1.064e-1, 3.635e-2, 6.955e-2, -1.323e-1],
              [4.811e-3, 7.052e-3, 2.407e-3, 4.614e-3, -8.793e-3],
              [5.883e-3, 8.641e-3, 2.950e-3, 5.643e-3, -1.075e-2]])
Q = np.diag([5.343e-4, 1e-8, 1e-8, 1e-8, 1e-8])
R = np.diag([1.96e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.82e-6])
BFM = np.array([5.0e-3, 3.3333333e-3, 5.4545455e-3, 2.3076923e-2, 5.0e-3])
NS, NC, NO = 4, 5, 5


def nominal():
    return tuple(np.array(MODEL[k]) for k in "abcd")


def closed_loop(truth):
    """State [x; xbar] with xbar(k) = A0 xhat(k-1) + B0 u(k-1); inputs w = [u; n]; output v."""
    a0, b0, c0, d0 = nominal()
    a, b, c, d = truth
    # y = c x + d u + n; v = y - c0 xbar - d0 u; xhat = xbar + K v; xbar+ = a0 xhat + b0 u
    f = np.block([[a, np.zeros((NS, NS))], [a0 @ K @ c, a0 @ (np.eye(NS) - K @ c0)]])
    bw = np.block([[b, np.zeros((NS, NO))], [b0 + a0 @ K @ (d - d0), a0 @ K]])
    cw = np.hstack([c, -c0])
    dw = np.hstack([d - d0, np.eye(NO)])
    return f, bw, cw, dw


def statistics(truth, bias, lags=3):
    f, bw, cw, dw = closed_loop(truth)
    w = sla.block_diag(Q, R)
    x = sla.solve_discrete_lyapunov(f, bw @ w @ bw.T)
    out = [cw @ x @ cw.T + dw @ w @ dw.T]
    for i in range(1, lags + 1):
        out.append(cw @ np.linalg.matrix_power(f, i) @ x @ cw.T + cw @ np.linalg.matrix_power(f, i - 1) @ bw @ w @ dw.T)
    # a constant bias enters as the sensor-noise input n = b
    drive = bw[:, NC:] @ bias
    xm = np.linalg.solve(np.eye(2 * NS) - f, drive)
    mean = cw @ xm + bias
    return mean, out


def bhatt(m1, s1, m2, s2):
    s = 0.5 * (s1 + s2)
    d = m1 - m2
    return d @ np.linalg.solve(s, d) / 8 + 0.5 * (np.linalg.slogdet(s)[1] - 0.5 * (np.linalg.slogdet(s1)[1] + np.linalg.slogdet(s2)[1]))


def main():
    models = [tuple(np.array(m[k]) for k in "abcd") for m in ENSEMBLE]
    a0, b0, c0, d0 = nominal()
    out = {"provenance": {"generator": "testdata/gen/kalman.py", "numpy": np.__version__,
                          "gain": "Table 5-2", "r": "[1.96e-6, 6.49e-7, 1.5e-6, 4.86e-7, 1.82e-6]",
                          "ensemble": "testdata/seed003/parity_reference.json models"},
           "gain": K.tolist(), "q": np.diag(Q).tolist(), "r": np.diag(R).tolist(), "bfm": BFM.tolist()}
    bias1 = np.zeros(NO)
    bias1[0] = BFM[0]
    m, lags = statistics(models[0], bias1)
    out["model0_sensor1"] = {"mean": m.tolist(), "lags": [x.tolist() for x in lags]}
    hyps = list(range(-NO, NO + 1))
    dens = []
    for h in hyps:
        b = np.zeros(NO)
        if h:
            b[abs(h) - 1] = np.sign(h) * BFM[abs(h) - 1]
        stats = [statistics(mm, b, 0) for mm in models]
        mean = np.mean([s[0] for s in stats], axis=0)
        cov = np.mean([s[1][0] + np.outer(s[0], s[0]) for s in stats], axis=0) - np.outer(mean, mean)
        dens.append((mean, cov))
    out["ensemble_table"] = {"hypotheses": hyps,
                             "b": [[float(bhatt(*di, *dj)) if i != j else 0.0 for j, dj in enumerate(dens)] for i, di in enumerate(dens)]}
    # Nominal truth: Table 5-5's configuration.
    dens0 = []
    for h in hyps:
        b = np.zeros(NO)
        if h:
            b[abs(h) - 1] = np.sign(h) * BFM[abs(h) - 1]
        mean, lags = statistics((a0, b0, c0, d0), b, 0)
        dens0.append((mean, lags[0]))
    out["nominal_table"] = {"b": [[float(bhatt(*di, *dj)) if i != j else 0.0 for j, dj in enumerate(dens0)] for i, di in enumerate(dens0)]}
    # Riccati design: fuel flow through B[:, 0] as process noise.
    g = b0[:, [0]]
    p = sla.solve_discrete_are(a0.T, c0.T, g @ Q[:1, :1] @ g.T, R)
    kf = p @ c0.T @ np.linalg.inv(c0 @ p @ c0.T + R)
    out["riccati_gain"] = kf.tolist()
    path = os.path.join(ROOT, "testdata", "seed003", "kalman_reference.json")
    with open(path, "w") as fh:
        json.dump(out, fh, indent=1)
        fh.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
