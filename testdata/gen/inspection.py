#!/usr/bin/env python3
"""Reference values for fdcert-reliability's inspection interval (latent
backup failures carried from flight to flight, averaged over M flights),
from the closed form of the two-state chain evaluated with mpmath at 60
digits -- a different algorithm from the library's flight-by-flight
recursion:

    l_j = T (1 - r^(j-1)) / (1 - r),   r = S_L - T,
    E_M = M F_H + (F_L - F_H) T / (1 - r) (M - (1 - r^M) / (1 - r)),

with T, S_L, F_H, F_L the transitions of the chain from the flight's
q1_hat, q2_hat, P[M_N], hat P_F and shock probability c (a system failure
renews the system, as an inspection does).

Usage:  python3 testdata/gen/inspection.py   (writes testdata/reliability/inspection.json)

Two kinds of case:
- "chain": the five flight probabilities given as exact doubles (random,
  log-uniform, with edge cases), M from 1 to 1e5;
- "window": Hu & Seiler's duplex example (MTBF 1000 h at 100 Hz, one-hour
  flights, N0 = 20, |r| > H on r = n + f) given as the per-frame q, P_F, P_D
  (exact doubles, computed here), the flight probabilities derived here in
  mpmath from eqs. (3)-(5) and (22), then the chain.
Each reference is [hi, lo] with hi + lo the mpmath value.
Requires mpmath (tested with 1.4.1); deterministic (random.Random(SEED)).
"""
import json
import os
import random

import mpmath as mp

SEED = 2025
mp.mp.dps = 60
OUT = os.path.join(os.path.dirname(__file__), "..", "reliability")


def pair(v):
    hi = float(v)
    return [hi, float(v - mp.mpf(hi))]


def chain(q1, q2, m, pf, c, flights):
    q1, q2, m, pf, c = (mp.mpf(x) for x in (q1, q2, m, pf, c))
    survive = 1 - c
    quiet = (1 - q1) * (1 - pf)
    f_h = c + survive * (q1 * q2 + pf * (1 - q1) * q2 + m * (1 - q2))
    t = survive * quiet * q2
    f_l = c + survive * (1 - quiet)
    r = survive * quiet * (1 - q2)  # S_L - T

    def latent(j):  # l_j = T (1 - r^(j-1)) / (1 - r)
        return t * (j - 1) if r == 1 else t * (1 - r ** (j - 1)) / (1 - r)

    # sum_{j=1..M} l_j = T / (1 - r) * (M - (1 - r^M) / (1 - r))
    if r == 1:
        latent_sum = t * flights * (flights - 1) / 2
    else:
        latent_sum = t / (1 - r) * (flights - (1 - r**flights) / (1 - r))
    expected = flights * f_h + (f_l - f_h) * latent_sum
    l_m = latent(flights)
    return {
        "expected_failures": pair(expected),
        "average_per_flight": pair(expected / flights),
        "first_flight": pair(f_h),
        "last_flight": pair((1 - l_m) * f_h + l_m * f_l),
        "latent_at_last": pair(l_m),
    }


def log_uniform(rng, lo, hi):
    return float(mp.mpf(10) ** mp.mpf(rng.uniform(lo, hi)))


def chain_cases(rng):
    cases = []
    fixed = [
        # (q1, q2, m/q1, pf, c, M)
        (1e-3, 1e-3, 0.27, 0.16, 0.0, 100),  # the paper's magnitudes
        (1e-3, 1e-3, 0.27, 0.16, 0.0, 1),
        (2.5e-9, 3e-9, 1e-3, 1e-7, 0.0, 100000),  # a good detector, tiny rates
        (0.2, 0.3, 1.0, 0.9, 0.01, 50),  # every primary failure missed
        (0.05, 0.05, 0.0, 1.0, 0.0, 7),  # a false alarm in every flight
        (0.0, 0.02, 0.0, 0.0, 0.0, 1000),  # the primary never fails, no false alarms
        (1e-4, 1e-4, 0.5, 1e-12, 1e-6, 10000),
    ]
    for q1, q2, frac, pf, c, flights in fixed:
        cases.append((q1, q2, float(mp.mpf(q1) * mp.mpf(frac)), pf, c, flights))
    for _ in range(40):
        q1 = log_uniform(rng, -10, -0.5)
        q2 = log_uniform(rng, -10, -0.5)
        m = float(mp.mpf(q1) * mp.mpf(rng.random()))
        pf = log_uniform(rng, -12, 0)
        c = 0.0 if rng.random() < 0.5 else log_uniform(rng, -12, -3)
        flights = rng.choice([1, 2, 3, 10, 100, 1000, 10000, 100000])
        cases.append((q1, q2, m, pf, c, flights))
    out = []
    for q1, q2, m, pf, c, flights in cases:
        out.append({
            "primary_fails": q1, "backup_fails": q2, "missed_detection": m, "false_alarm": pf,
            "common_cause": c, "flights": flights, "expect": chain(q1, q2, m, pf, c, flights),
        })
    return out


def window_cases():
    rate, n0, frames = mp.mpf(100), 20, 360000
    q = -mp.expm1(-1 / (rate * 1000 * 3600))
    out = []
    for h, f, flights in [(5.03, 3.5, 100), (5.03, 3.5, 1000), (6.5, 3.5, 100), (4.0, 5.0, 100)]:
        h, f = mp.mpf(h), mp.mpf(f)
        pf = float(mp.erfc(h / mp.sqrt(2)))
        pd = float((mp.erfc((h - f) / mp.sqrt(2)) + mp.erfc((h + f) / mp.sqrt(2))) / 2)
        qq, pfm, pdm = mp.mpf(float(q)), mp.mpf(pf), mp.mpf(pd)
        q_hat = 1 - (1 - qq) ** frames
        x = (1 - pfm) * (1 - qq)
        missed = qq * (1 - pdm) ** n0 * (1 - x**frames) / (1 - x)  # eq. (22) without q2
        pf_hat = 1 - (1 - pfm) ** frames
        expect = chain(q_hat, q_hat, missed, pf_hat, 0, flights)
        out.append({
            "q": float(q), "p_f": pf, "p_d": pd, "n0": n0, "frames": frames, "flights": flights,
            "threshold": float(h), "fault": float(f), "expect": expect,
        })
    return out


def main():
    rng = random.Random(SEED)
    doc = {
        "provenance": f"testdata/gen/inspection.py, mpmath {mp.__version__}, {mp.mp.dps} digits, seed {SEED}",
        "chain": chain_cases(rng),
        "window": window_cases(),
    }
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(OUT, "inspection.json"), "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
