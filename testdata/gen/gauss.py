#!/usr/bin/env python3
"""Reference values for fdcert-gauss, computed with mpmath at high precision.

Usage:  python3 testdata/gen/gauss.py [erf|normal|interval|bvn|box|isf ...]
        (writes testdata/gauss/*.json; box also writes sidak and extended_sidak)

Every input is an exact IEEE double (a Python float); every reference value is
stored as a pair [hi, lo] of doubles with hi + lo equal to the mpmath value to
about 32 significant digits, so that a test can measure errors well below one
ulp of the result.  Bivariate and box probabilities are one-dimensional
integrals evaluated twice, in the two orders of integration (different
integrands); a case is kept only when the two agree to 1e-20 relative.

Requires: mpmath (tested with 1.3.0).  Deterministic: the random cases come
from random.Random(SEED + index of the generator).
"""
import json
import math
import multiprocessing
import os
import random
import sys

import mpmath as mp

SEED = 20261213
DPS = 45
mp.mp.dps = DPS
OUT = os.path.join(os.path.dirname(__file__), "..", "gauss")


def pair(v):
    """Split an mpf into [hi, lo] doubles."""
    v = mp.mpf(v)
    hi = float(v)
    lo = float(v - mp.mpf(hi))
    return [hi, lo]


def sf(x):
    return mp.erfc(x / mp.sqrt(2)) / 2


def cdf(x):
    return mp.erfc(-x / mp.sqrt(2)) / 2


def inside(eps, mean, sd):
    """P(|Z| <= eps), Z ~ N(mean, sd^2), by the side that does not cancel."""
    eps, mean, sd = mp.mpf(eps), mp.mpf(mean), mp.mpf(sd)
    a = (-eps - mean) / sd
    b = (eps - mean) / sd
    if a >= 0:
        v = sf(a) - sf(b)
    elif b <= 0:
        v = cdf(b) - cdf(a)
    else:
        v = 1 - sf(b) - cdf(a)
    # Guard against cancellation: redo with a direct integral if the
    # difference lost more than 20 digits.
    big = max(abs(sf(a)), abs(sf(b)), abs(cdf(a)), abs(cdf(b)))
    if v == 0 or big / v > mp.mpf(10) ** 20:
        # mpmath's tolerance is absolute: scale by the larger end value.
        peak = max(phi(a), phi(b))
        v = peak * mp.quad(lambda x: phi(x) / peak, mp.linspace(a, b, 9), method="gauss-legendre")
    return v


def outside(eps, mean, sd):
    eps, mean, sd = mp.mpf(eps), mp.mpf(mean), mp.mpf(sd)
    return sf((eps - mean) / sd) + sf((eps + mean) / sd)


def phi(x):
    x = mp.mpf(x)
    return mp.exp(-x * x / 2) / mp.sqrt(2 * mp.pi)


def cond_integral(lo, hi, k, rho, cond):
    """int_lo^hi phi(x) cond(x) dx for a log-concave integrand: the mode by
    ternary search on the log integrand, then `peaked_integral`."""
    f = lambda x: mp.log(phi(x)) + mp.log(cond(x))
    right = hi if hi != mp.inf else max(lo, abs(rho * k)) + 80
    a, b = mp.mpf(lo), mp.mpf(right)
    for _ in range(200):
        m1, m2 = a + (b - a) / 3, b - (b - a) / 3
        if f(m1) < f(m2):
            a = m1
        else:
            b = m2
    return peaked_integral(f, mp.mpf(lo), right, (a + b) / 2, mp.mpf("0.5"))


def bvn_upper(h, k, rho):
    h, k, rho = mp.mpf(h), mp.mpf(k), mp.mpf(rho)
    s = mp.sqrt((1 - rho) * (1 + rho))
    v1 = cond_integral(h, mp.inf, k, rho, lambda x: sf((k - rho * x) / s))
    v2 = cond_integral(k, mp.inf, h, rho, lambda y: sf((h - rho * y) / s))
    return v1, v2


def peaked_integral(logf, lo, hi, peak, first_step):
    """int_lo^hi exp(logf(x)) dx for an integrand unimodal about `peak`.

    The interval is cut into pieces across which logf changes by at most 1/2
    (trying steps from `first_step` down), until logf is 130 below its peak
    (e^-130 ~ 1e-57), and each piece is integrated by mpmath's Gauss-Legendre
    rule.  mpmath's quadrature tolerance is absolute, so the integrand is
    divided by its peak value."""
    fmax = logf(peak)

    def walk(limit, direction):
        pts = [peak]
        x, fx = peak, fmax
        while (limit - x) * direction > 0 and fx > fmax - 130:
            dx = first_step
            while True:
                xn = x + direction * dx
                if (limit - xn) * direction < 0:
                    xn = limit
                fn = logf(xn)
                if abs(fn - fx) <= 0.5 or dx < mp.mpf("1e-40"):
                    break
                dx /= 2
            x, fx = xn, fn
            pts.append(x)
        return pts

    pts = sorted(set(walk(lo, -1)) | set(walk(hi, 1)))
    scale = mp.exp(fmax)
    return scale * mp.quad(lambda x: mp.exp(logf(x)) / scale, pts, method="gauss-legendre")


def box(t, rho):
    """(escape, stay) = P(|X|<=t,|Y|>t), P(|X|<=t,|Y|<=t), |rho| < 1.

    escape = 2 P(|X| <= t, Y > t) two ways: (1) conditioning on X,
    int_{-t}^{t} phi(x) Q((t - rho x)/s) dx; (2) Plackett's identity
    d/drho P(X > h, Y > k) = phi2(h, k, rho), which gives
    P(|X| <= t, Y > t) = (1 - 2Q(t)) Q(t) - int_0^|rho| [e^{-t²/(1+r)} - e^{-t²/(1-r)}] / (2 pi sqrt(1-r²)) dr.
    stay = P(|X| <= t) - escape.
    """
    t, rho = mp.mpf(t), abs(mp.mpf(rho))
    s = mp.sqrt((1 - rho) * (1 + rho))
    e1 = 2 * cond_integral(-t, t, t, rho, lambda x: sf((t - rho * x) / s))

    def log_dens(r):
        d = mp.exp(-t * t / (1 + r)) - mp.exp(-t * t / (1 - r))
        return mp.log(d / (2 * mp.pi * mp.sqrt((1 - r) * (1 + r)))) if d > 0 else mp.mpf(-10 ** 6)

    q = sf(t)
    base = (1 - 2 * q) * q
    drop = peaked_integral(log_dens, mp.mpf(0), rho, rho, rho / 8) if rho > 0 else mp.mpf(0)
    e2 = 2 * (base - drop)
    inside_t = 1 - 2 * q
    return (e1, e2), (inside_t - e1, inside_t - e2)


def agree(a, b, tol=mp.mpf("1e-20")):
    if a == 0 and b == 0:
        return True
    return abs(a - b) <= tol * max(abs(a), abs(b))


def dump(name, meta, cases):
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name + ".json")
    doc = {
        "provenance": {
            "script": "testdata/gen/gauss.py",
            "tool": "mpmath %s" % mp.__version__,
            "digits": DPS,
            "seed": SEED,
            "format": "inputs are exact doubles; each reference is [hi, lo] with hi+lo the mpmath value",
        },
        "function": name,
        **meta,
        "cases": cases,
    }
    with open(path, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print("wrote", path, len(cases), "cases", file=sys.stderr)


def gen_erf(rng):
    xs = [0.0, 5e-324, 1e-300, 1e-20, 1e-8, 0.1, 0.46875, 0.46875000000000006, 0.5, 1.0,
          2.0, 3.999999999999999, 4.0, 4.000000000000001, 5.0, 6.0, 10.0, 20.0, 26.0, 26.5, 26.55]
    xs += [rng.uniform(-6, 6) for _ in range(300)]
    xs += [10 ** rng.uniform(-300, 0) for _ in range(40)]
    xs += [rng.uniform(6, 26.5) for _ in range(100)]
    xs += [-x for x in xs[:20]]
    cases = [{"x": x, "erf": pair(mp.erf(x)), "erfc": pair(mp.erfc(x))} for x in xs]
    dump("erf", {}, cases)


def gen_normal(rng):
    xs = [0.0, 1e-300, -1e-300, 0.6629126073623883, -0.6629126073623883, 1.0, -1.0, 5.0, 8.0,
          -8.0, 10.0, 20.0, 30.0, 37.0, 37.5, -37.5, -40.0]
    xs += [rng.uniform(-10, 10) for _ in range(200)]
    xs += [rng.uniform(10, 37.5) for _ in range(150)]
    cases = [{"x": x, "cdf": pair(cdf(x)), "sf": pair(sf(x)), "pdf": pair(phi(x))} for x in xs]
    dump("normal", {}, cases)
    lx = [0.0, 1.0, 10.0, 37.0, 38.0, 40.0, 100.0, 1000.0, 1e4, 1e5, -1.0, -10.0, -30.0, -40.0]
    lx += [rng.uniform(-40, 40) for _ in range(100)]
    lx += [10 ** rng.uniform(1, 5) for _ in range(100)]
    # ln(1 - tiny) needs log1p at 45 digits for x << 0.
    ln_sf = lambda x: mp.log(sf(x)) if x >= 0 else mp.log1p(-cdf(x))
    cases = [{"x": x, "ln_sf": pair(ln_sf(x))} for x in lx]
    dump("ln_norm_sf", {}, cases)


def gen_interval(rng):
    cases = []
    fixed = [(2.0, 0.0, 1.0), (0.0, 0.0, 1.0), (5.0, 0.3, 0.1), (7.7, 0.0, 1.0),
             (8.2, 0.0, 1.0), (38.0, 0.0, 1.0), (1.0, 38.0, 1.0), (1.0, -40.0, 1.0),
             (1e-3, 30.0, 1.0), (1e-10, 0.0, 1.0), (1e-8, 36.0, 1.0), (3.0, 3.0, 1e-6)]
    for _ in range(250):
        sd = 10 ** rng.uniform(-3, 3)
        eps = sd * 10 ** rng.uniform(-4, 1.6)
        mean = sd * rng.uniform(-40, 40) * rng.choice([0.0, 0.1, 1.0])
        fixed.append((eps, mean, sd))
    for _ in range(50):
        # the other probability ~ 1e-16 .. 1e-300: eps far out
        sd = 10 ** rng.uniform(-2, 2)
        eps = sd * rng.uniform(8, 37)
        mean = sd * rng.uniform(-3, 3)
        fixed.append((eps, mean, sd))
    for eps, mean, sd in fixed:
        cases.append({"eps": eps, "mean": mean, "sd": sd,
                      "outside": pair(outside(eps, mean, sd)),
                      "inside": pair(inside(eps, mean, sd))})
    dump("interval", {}, cases)


def gen_bvn(rng):
    fixed = [(0.0, 0.0, 0.0), (0.0, 0.0, 0.5), (0.0, 0.0, -0.5), (1.0, 1.0, 0.999999),
             (5.0, 5.0, -0.9), (-5.0, -5.0, -0.9), (7.7, 7.7, 0.99), (20.0, 20.0, 0.5),
             (30.0, 25.0, 0.9), (37.0, 37.0, 0.999999), (-38.0, 38.0, 0.3), (38.0, -38.0, -0.3),
             (10.0, -10.0, -0.999999), (3.0, 2.0, 0.999), (0.1, 0.2, -0.999999), (25.0, 5.0, 0.2),
             (-3.0, -4.0, 0.7), (2.0, 30.0, 0.99)]
    for _ in range(400):
        kind = rng.random()
        if kind < 0.35:
            h, k = rng.uniform(-6, 6), rng.uniform(-6, 6)
        elif kind < 0.7:
            h, k = rng.uniform(-38, 38), rng.uniform(-38, 38)
        else:
            h = rng.uniform(5, 37)
            k = h * rng.uniform(0.5, 1.0)
        r = rng.random()
        if r < 0.6:
            rho = rng.uniform(-0.99, 0.99)
        else:
            rho = rng.choice([-1, 1]) * (1 - 10 ** rng.uniform(-6, -1))
        fixed.append((h, k, rho))
    # h and k of opposite signs with rho near -1: the conditional argument k - rho x
    # cancels, and Q's transition from 1 to 0 is ~1e-3 wide (the cases a review found).
    # Three where fdcert-gauss once lost up to 2.5e-8 (the transition's tail hidden in one panel).
    fixed += [(-13.39637768866968, 12.612979728562848, -0.9999984832612362),
              (15.886046872006172, -16.4418918212968, -0.9999987877231995),
              (20.346303086924046, -21.042554684989177, -0.9999981541693418)]
    near = random.Random(SEED + 100)
    for _ in range(60):
        h = near.uniform(2, 27)
        k = -h - 10 ** near.uniform(-3, 0.5)
        rho = -(1 - 10 ** near.uniform(-6, -1))
        fixed.append((k, h, rho) if near.random() < 0.5 else (h, k, rho))
    # The integrand steep at its lower limit: rho near -1 and k - rho h = g s with
    # g = 3 .. 30, so that its slope there, about g |rho| / s, reaches 2e4.  A node
    # rounded to the ulp of h (~2e-15) moves the integrand by up to 4e-11 there, so
    # the quadrature must place its nodes by their offset from the limit.
    steep = random.Random(SEED + 101)
    for _ in range(40):
        h = steep.uniform(2, 30)
        rho = -(1 - 10 ** steep.uniform(-6, -2))
        s = math.sqrt((1 - rho) * (1 + rho))
        g = steep.uniform(3, min(30, math.sqrt(1300 - h * h)))
        fixed.append((h, g * s + rho * h, rho))
    cases = []
    with multiprocessing.Pool() as pool:
        values = pool.starmap(bvn_upper, fixed)
    for (h, k, rho), (v1, v2) in zip(fixed, values):
        if not agree(v1, v2):
            print("bvn disagree", h, k, rho, v1, v2, file=sys.stderr)
            continue
        if v1 < mp.mpf("1e-300"):
            continue
        cases.append({"h": h, "k": k, "rho": rho, "p": pair(v1)})
    dump("bvn_upper", {}, cases)


def gen_box(rng):
    fixed = [(7.7, 0.99), (7.7, 0.0), (0.01, 0.5), (1e-4, 0.999), (3.0, -0.9), (1.0, 0.999999),
             (20.0, 0.9), (30.0, 0.5), (37.0, 0.999), (5.0, 0.999999), (2.0, -0.999999)]
    for _ in range(150):
        t = 10 ** rng.uniform(-3, 1.57)
        if rng.random() < 0.5:
            rho = rng.uniform(-0.99, 0.99)
        else:
            rho = rng.choice([-1, 1]) * (1 - 10 ** rng.uniform(-6, -1))
        fixed.append((t, rho))
    cases = []
    with multiprocessing.Pool() as pool:
        results = pool.starmap(box, fixed)
    for (t, rho), ((e1, e2), (s1, s2)) in zip(fixed, results):
        if not agree(e1, e2) or not agree(s1, s2, mp.mpf("1e-20")):
            print("box disagree", t, rho, e1, e2, s1, s2, file=sys.stderr)
            continue
        if e1 < mp.mpf("1e-300"):
            continue
        cases.append({"t": t, "rho": rho, "escape": pair(e1), "stay": pair(s1)})
    dump("box", {}, cases)
    return cases


def gen_sidak(rng, box_cases):
    cases = []
    for p1 in [1e-300, 1e-20, 1e-12, 3e-9, 1e-3, 0.5]:
        for n in [1, 2, 100, 360000, 10 ** 9]:
            L = n * mp.log1p(-mp.mpf(p1))
            cases.append({"p1": p1, "n": n, "bound": pair(-mp.expm1(L))})
    dump("sidak", {}, cases)
    ext = []
    params = [(1.0, 0.99, 7.7, 360000), (1.0, 0.0, 7.7, 360000), (2.5, 1.2, 9.0, 1000),
              (1.0, 0.9, 3.0, 100), (1.0, -0.5, 4.0, 2), (1.0, 0.5, 6.0, 3), (4.0, 3.96, 30.0, 10 ** 9),
              (1.0, 0.999, 12.0, 360000), (1.0, 0.3, 1.0, 50)]
    for _ in range(30):
        b0 = 10 ** rng.uniform(-2, 2)
        rho = rng.uniform(-0.95, 0.995)
        t = mp.sqrt(b0) * rng.uniform(1, 12)
        params.append((b0, float(rho * b0), float(t), int(10 ** rng.uniform(0.4, 9))))
    args = [(mp.mpf(T) / mp.sqrt(mp.mpf(b0)), mp.mpf(b1) / mp.mpf(b0)) for b0, b1, T, n in params]
    with multiprocessing.Pool() as pool:
        boxes = pool.starmap(box, args)
    for (b0, b1, T, n), (t, rho), ((esc, _), _) in zip(params, args, boxes):
        q1 = inside(t, 0, 1)
        # ln(1 - bound) = (n-2) ln(1 - esc/q1) + ln(Q2), with 1 - Q2 = P(|X| > t) + esc
        # formed directly: Q2 itself rounds to 1 at 45 digits when t >= 15.
        L = (n - 2) * mp.log1p(-esc / q1) + mp.log1p(-(2 * sf(t) + esc))
        ext.append({"beta0": b0, "beta1": b1, "threshold": float(T), "n": n,
                    "bound": pair(-mp.expm1(L))})
    dump("extended_sidak", {}, ext)


def gen_isf(rng):
    """Q^-1(p): the x with sf(x) = p, by findroot at 45 digits from a bracketing bisection."""
    ps = [1e-300, 1e-200, 1e-100, 1e-50, 1e-20, 1e-16, 1e-10, 1e-6, 1e-3, 0.0015, 0.01, 0.025, 0.05, 0.1,
          0.25, 0.4999999999999999, 0.5, 0.5000000000000001, 0.75, 0.9, 0.99, 0.999999, 1 - 1e-12, 1 - 1e-16]
    ps += [10 ** rng.uniform(-300, -1) for _ in range(150)]
    ps += [rng.uniform(0.0, 1.0) for _ in range(100)]
    cases = []
    for p in ps:
        target = mp.mpf(p)
        lo, hi = mp.mpf(-40), mp.mpf(40)
        for _ in range(80):
            mid = (lo + hi) / 2
            if sf(mid) > target:
                lo = mid
            else:
                hi = mid
        x = mp.findroot(lambda t: sf(t) - target, (lo + hi) / 2)
        cases.append({"p": p, "isf": pair(x)})
    dump("norm_isf", {}, cases)


def main():
    """Run every generator, or those named on the command line (erf, normal,
    interval, bvn, box, isf): each draws from its own seeded stream."""
    parts = {"erf": gen_erf, "normal": gen_normal, "interval": gen_interval, "bvn": gen_bvn}
    wanted = sys.argv[1:] or list(parts) + ["box", "isf"]
    for i, name in enumerate(list(parts) + ["box", "isf"]):
        if name not in wanted:
            continue
        rng = random.Random(SEED + i)
        if name == "box":
            gen_sidak(rng, gen_box(rng))
        elif name == "isf":
            gen_isf(rng)
        else:
            parts[name](rng)


if __name__ == "__main__":
    main()
