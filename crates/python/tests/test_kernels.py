"""The Gaussian kernels over numpy arrays: shapes and broadcasting as numpy's, every
path (scalar, batch, broadcast, strided, lists, ints) giving the same bits, the
documented accuracy against mpmath, NaN in / NaN out, and errors as ValueError."""

from __future__ import annotations

import mpmath
import numpy as np
import pytest

import fdcert

mpmath.mp.dps = 40

RNG = np.random.default_rng(20261215)


def rel(a: float, b) -> float:
    b = float(b)
    return abs(a - b) / abs(b)


@pytest.mark.parametrize(
    "f, exact, xs, tol",
    [
        (fdcert.norm_sf, lambda x: mpmath.ncdf(-x), [-5.0, -0.3, 0.0, 1.0, 8.0, 20.0, 37.0], 1e-14),
        (fdcert.norm_cdf, lambda x: mpmath.ncdf(x), [-37.0, -20.0, -8.0, 0.5, 6.0], 1e-14),
        (fdcert.erfc, lambda x: mpmath.erfc(x), [-3.0, 0.1, 2.0, 10.0, 26.0], 1e-15),
        (fdcert.erf, lambda x: mpmath.erf(x), [-2.0, 1e-8, 0.5, 3.0], 1e-15),
        (fdcert.norm_pdf, lambda x: mpmath.npdf(x), [0.0, 3.0, -30.0], 1e-15),
        (fdcert.ln_norm_sf, lambda x: mpmath.log(mpmath.ncdf(-x)), [-10.0, 0.0, 40.0, 1e3], 1e-14),
    ],
)
def test_one_argument_kernels_meet_their_documented_accuracy(f, exact, xs, tol):
    got = f(np.array(xs))
    for x, g in zip(xs, got):
        assert rel(float(g), exact(mpmath.mpf(x))) <= tol, (f.__name__, x)


def test_interval_and_bivariate_kernels_meet_their_documented_accuracy():
    for eps, m, sd in [(3.0, 0.0, 1.0), (2.0, 9.0, 0.5), (5.0, 1.0, 2.0)]:
        e, m_, s = map(mpmath.mpf, (eps, m, sd))
        out = mpmath.ncdf((-e - m_) / s) + mpmath.ncdf((m_ - e) / s)
        inside = mpmath.ncdf((e - m_) / s) - mpmath.ncdf((-e - m_) / s)  # the small side directly
        assert rel(float(fdcert.prob_outside(eps, m, sd)), out) <= 1e-13
        assert rel(float(fdcert.prob_inside(eps, m, sd)), inside) <= 1e-13
    # P(X > h, Y > k) by one mpmath quadrature of φ(x) Q((k - ρx)/√(1-ρ²)).
    for h, k, rho in [(0.0, 0.0, 0.5), (4.0, 5.0, 0.9), (6.0, 6.0, -0.3)]:
        r = mpmath.mpf(rho)
        ref = mpmath.quad(lambda x: mpmath.npdf(x) * mpmath.ncdf(-(k - r * x) / mpmath.sqrt(1 - r * r)), [h, h + 2, mpmath.inf])
        assert rel(float(fdcert.bvn_upper(h, k, rho)), ref) <= 1e-12, (h, k, rho)


@pytest.mark.parametrize("f", [fdcert.norm_sf, fdcert.erfc, fdcert.ln_norm_sf])
def test_shapes_and_paths_give_the_same_bits(f):
    x = RNG.normal(scale=6.0, size=(4, 5, 3))
    whole = f(x)
    assert whole.shape == x.shape and whole.dtype == np.float64
    scalars = np.array([float(f(v)) for v in x.ravel()]).reshape(x.shape)
    assert whole.tobytes() == scalars.tobytes()
    strided = f(x[:, ::2, :])  # a non-contiguous view
    assert strided.tobytes() == whole[:, ::2, :].copy().tobytes()
    assert f(x.tolist()).tobytes() == whole.tobytes()
    assert isinstance(f(1.0), np.float64) and f(np.array([])).shape == (0,)
    assert np.isnan(f(np.nan)) and f(np.array([3], dtype=np.int64))[0] == f(3.0)


def test_interval_batch_path_equals_broadcast_path():
    means = RNG.normal(scale=10.0, size=1000)
    batch = fdcert.prob_outside(2.5, means, 0.7)  # one eps, one sd: the batch kernel
    each = fdcert.prob_outside(np.full(1000, 2.5), means, np.full(1000, 0.7))
    assert batch.tobytes() == each.tobytes()
    inside = fdcert.prob_inside([[1.0], [2.0]], means[:3], 1.0)
    assert inside.shape == (2, 3)
    assert inside[1, 2] == fdcert.prob_inside(2.0, means[2], 1.0)


def test_broadcasting_follows_numpy():
    t = np.linspace(1.0, 6.0, 4)[:, None]
    rho = np.array([0.0, 0.5, 0.99])
    out = fdcert.box_escape(t, rho)
    assert out.shape == (4, 3)
    assert out[2, 1] == fdcert.box_escape(t[2, 0], rho[1])
    assert fdcert.box3_escape(3.0, [0.1, 0.2], 0.0).shape == (2,)
    with pytest.raises(ValueError):
        fdcert.bvn_upper(np.zeros(3), np.zeros(4), 0.5)


def test_sidak_bounds_vectorise_and_refuse_bad_counts():
    p1 = np.array([1e-9, 1e-6])
    exact = -np.expm1(360000 * np.log1p(-p1))
    assert np.all(np.abs(fdcert.sidak_bound(p1, 360000) / exact - 1) < 1e-14)
    ext = fdcert.extended_sidak_bound(1.0, np.array([0.0, 0.5, 0.9]), 5.0, 3.6e5)
    assert ext.shape == (3,) and np.all(np.diff(ext) < 0)  # more correlation, fewer alarms
    with pytest.raises(fdcert.FdcertError, match=r"n = 2.5: must be a whole number"):
        fdcert.sidak_bound(1e-9, 2.5)
    with pytest.raises(fdcert.FdcertError):
        fdcert.extended_sidak_bound(1.0, 1.5, 5.0, 100)  # |β1| >= β0
    assert issubclass(fdcert.FdcertError, ValueError)
