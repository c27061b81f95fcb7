#!/usr/bin/env python3
"""The numpy/scipy side of `cargo xtask bench-compare`: times what a user of
those libraries would write for the computations fdcert is timed on, on the
inputs xtask wrote (argument: the inputs JSON), and prints the seconds per
call as JSON on stdout.

The pitot sum is testdata/gen/seed000.py's vectorised exact sum over all
failure-time pairs (scipy.special.erfc; the model and responses computed by
that script, outside the timing).  Requires numpy and scipy.
"""
import json
import os
import sys
import time

import numpy as np
import scipy
from scipy.linalg import solve_discrete_are, solve_discrete_lyapunov
from scipy.special import erfc
from scipy.stats import multivariate_normal

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "testdata", "gen"))
import seed000  # noqa: E402


def seconds_per_call(f):
    """Median of five batches, each repeated until it lasts at least 0.2 s."""
    start = time.perf_counter()
    f()
    once = max(time.perf_counter() - start, 1e-9)
    reps = max(1, int(np.ceil(0.2 / once)))
    batches = []
    for _ in range(5):
        t = time.perf_counter()
        for _ in range(reps):
            f()
        batches.append((time.perf_counter() - t) / reps)
    return sorted(batches)[2]


def main():
    with open(sys.argv[1]) as fh:
        inp = json.load(fh)
    out = {"versions": "numpy %s, scipy %s, Python %s" % (np.__version__, scipy.__version__, sys.version.split()[0])}

    a = 0.003
    horizon = max(inp["pitot_steps"])
    mean, sd = seed000.moments(a, horizon, "zoh")
    for k in inp["pitot_steps"]:
        g_t, g_s = seed000.responses_at(a, k)
        out["pitot_%d" % k] = seconds_per_call(
            lambda: [seed000.metrics(k, mean[k], sd[k], g_t, g_s, eps) for eps in (2.0, 3.5, 5.0)])

    kern = inp["kernel"]
    means, xs = np.array(kern["means"]), np.array(kern["xs"])
    eps, z = kern["eps"], np.sqrt(2) * kern["sd"]
    out["prob_outside"] = seconds_per_call(lambda: 0.5 * (erfc((eps - means) / z) + erfc((eps + means) / z)))
    out["erfc"] = seconds_per_call(lambda: erfc(xs))

    tails = inp["bvn_tails"]
    out["bvn_upper"] = seconds_per_call(
        lambda: [multivariate_normal.cdf([-h, -k], mean=[0, 0], cov=[[1, r], [r, 1]]) for h, k, r in tails]) / len(tails)
    boxes = inp["boxes"]
    out["box_escape"] = seconds_per_call(
        lambda: [1 - multivariate_normal.cdf([t, t], mean=[0, 0], cov=[[1, r], [r, 1]], lower_limit=[-t, -t])
                 for t, r in boxes]) / len(boxes)

    for s in inp["systems"]:
        A, C, Q = np.array(s["a"]), np.array(s["c"]), np.array(s["q"])
        R = np.eye(C.shape[0])
        out["dlyap_%d" % s["n"]] = seconds_per_call(lambda: solve_discrete_lyapunov(A, Q))
        out["kalman_%d" % s["n"]] = seconds_per_call(lambda: solve_discrete_are(A.T, C.T, Q, R))
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
