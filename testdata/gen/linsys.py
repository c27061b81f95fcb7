#!/usr/bin/env python3
"""Reference values for fdcert-linsys from scipy and numpy (independent
implementations: scipy.linalg.solve_discrete_lyapunov, solve_discrete_are,
expm).

Usage:  python3 testdata/gen/linsys.py     (writes testdata/linsys/systems.json)

40 random systems of order 1..12 with spectral radius up to 0.999, complex
eigenvalue pairs and some non-normality.  For each: the Lyapunov solution
X = A X A' + B B', the filter DARE solution P (a-priori covariance) and the
Kalman gains, expm(A_c dt) of a continuous matrix, the H2 norm and the
autocovariances beta_0..beta_5 computed from scipy's X.  Matrices are stored
as arrays of rows.  Requires numpy, scipy (tested with scipy 1.17).
Deterministic: numpy.random.default_rng(SEED).
"""
import json
import os

import numpy as np
import scipy
import scipy.linalg as sla

SEED = 3003
OUT = os.path.join(os.path.dirname(__file__), "..", "linsys")


def random_stable(rng, n, rho):
    """A real matrix with spectral radius rho: rotation-scaling blocks, an
    orthogonal similarity, and a small strictly upper triangular part."""
    t = np.zeros((n, n))
    i = 0
    radii = rng.uniform(0.1, 1.0, size=n) * rho
    radii[0] = rho
    while i < n:
        if i + 1 < n and rng.random() < 0.6:
            r, th = radii[i], rng.uniform(0.05, np.pi - 0.05)
            t[i:i + 2, i:i + 2] = r * np.array([[np.cos(th), np.sin(th)], [-np.sin(th), np.cos(th)]])
            i += 2
        else:
            t[i, i] = radii[i] * rng.choice([-1, 1])
            i += 1
    t += np.triu(rng.normal(scale=0.3, size=(n, n)), 2)
    q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    return q @ t @ q.T


def rows(m):
    return np.atleast_2d(m).tolist()


def main():
    rng = np.random.default_rng(SEED)
    systems = []
    for case in range(40):
        n = 1 + case % 12
        m = 1 + rng.integers(0, 3)
        p = 1 + rng.integers(0, 3)
        rho = [0.3, 0.8, 0.95, 0.99, 0.999][case % 5]
        a = random_stable(rng, n, rho)
        b = rng.normal(size=(n, m))
        c = rng.normal(size=(p, n))
        d = rng.normal(size=(p, m)) * rng.choice([0.0, 1.0])
        x = sla.solve_discrete_lyapunov(a, b @ b.T)
        q = b @ b.T + 1e-3 * np.eye(n)
        r = np.eye(p) * rng.uniform(0.1, 2.0)
        pdare = sla.solve_discrete_are(a.T, c.T, q, r)
        s_inn = c @ pdare @ c.T + r
        kf = pdare @ c.T @ np.linalg.inv(s_inn)
        ac = rng.normal(size=(n, n)) * rng.uniform(0.2, 3.0)
        dt = 0.1
        beta = [c @ x @ c.T + d @ d.T]
        g = a @ x @ c.T + b @ d.T
        for _ in range(5):
            beta.append(c @ g)
            g = a @ g
        systems.append({
            "a": rows(a), "b": rows(b), "c": rows(c), "d": rows(d),
            "spectral_radius": float(max(abs(np.linalg.eigvals(a)))),
            "lyapunov_x": rows(x),
            "q": rows(q), "r": rows(r),
            "dare_p": rows(pdare), "filter_gain": rows(kf), "predictor_gain": rows(a @ kf),
            "ac": rows(ac), "dt": dt, "expm_ac_dt": rows(sla.expm(ac * dt)),
            "h2_norm": float(np.sqrt(np.trace(beta[0]))),
            "autocovariances": [rows(bl) for bl in beta],
        })
    os.makedirs(OUT, exist_ok=True)
    doc = {"provenance": {"script": "testdata/gen/linsys.py", "tool": "scipy %s, numpy %s" % (scipy.__version__, np.__version__),
                          "seed": SEED, "format": "matrices as arrays of rows"},
           "systems": systems}
    with open(os.path.join(OUT, "systems.json"), "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")


if __name__ == "__main__":
    main()
