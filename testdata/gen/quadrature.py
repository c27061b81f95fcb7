#!/usr/bin/env python3
"""Quadrature tables used in fdcert-gauss, recomputed with mpmath.

Prints the 16-point Gauss-Legendre rule on [0, 1] of crates/gauss/src/interval.rs
the 6-, 12- and 20-point rules on [-1, 1] (negative nodes) of
crates/gauss/src/genz.rs, and the 10-point rule of the panels in
crates/gauss/src/bivariate.rs.
The 7/15-point Gauss-Kronrod pair of crates/gauss/src/quad.rs is the standard
QUADPACK table (Piessens et al. 1983); a unit test there checks that it
integrates every polynomial of degree <= 22 exactly.
"""
import mpmath as mp

mp.mp.dps = 40


def legendre(n, x):
    p0, p1 = mp.mpf(1), x
    for k in range(2, n + 1):
        p0, p1 = p1, ((2 * k - 1) * x * p1 - (k - 1) * p0) / k
    return p1, n * (x * p1 - p0) / (x * x - 1)


def gauss_legendre_01(n):
    out = []
    for i in range(1, n + 1):
        x = mp.cos(mp.pi * (i - mp.mpf(1) / 4) / (n + mp.mpf(1) / 2))
        for _ in range(100):
            p, dp = legendre(n, x)
            dx = p / dp
            x -= dx
            if abs(dx) < mp.mpf(10) ** -38:
                break
        _, dp = legendre(n, x)
        out.append(((1 - x) / 2, 1 / ((1 - x * x) * dp * dp)))
    return sorted(out)


if __name__ == "__main__":
    print("// 16 points on [0, 1]")
    for x, w in gauss_legendre_01(16)[:8]:
        print("    (%r, %r)," % (float(x), float(w)))
    for n in (6, 10, 12, 20):
        print("// %d points on [-1, 1], negative half: (node, weight)" % n)
        for x, w in gauss_legendre_01(n)[: n // 2]:
            print("    (%r, %r)," % (float(2 * x - 1), float(2 * w)))
