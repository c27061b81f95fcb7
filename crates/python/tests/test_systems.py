"""Systems from numpy arrays and from python-control: dlyap and the Kalman filter
against scipy, the H2 norm against its defining Lyapunov equation, and bad systems
refused with a message that names what is wrong."""

from __future__ import annotations

import control
import numpy as np
import pytest
import scipy.linalg

import fdcert

RNG = np.random.default_rng(7)


def stable(n: int) -> np.ndarray:
    a = RNG.normal(size=(n, n))
    return 0.9 * a / max(abs(np.linalg.eigvals(a)))


@pytest.mark.parametrize("n", [1, 4, 16])
def test_dlyap_and_kalman_agree_with_scipy(n):
    a = stable(n)
    q = RNG.normal(size=(n, n))
    q = q @ q.T
    x = fdcert.dlyap(a, q)
    ref = scipy.linalg.solve_discrete_lyapunov(a, q)
    assert np.max(np.abs(x - ref)) <= 1e-10 * np.max(np.abs(ref))
    c = RNG.normal(size=(2, n))
    k = fdcert.kalman_steady_state(a, c, q, np.eye(2))
    p = scipy.linalg.solve_discrete_are(a.T, c.T, q, np.eye(2))
    assert np.max(np.abs(k["p"] - p)) <= 1e-9 * np.max(np.abs(p))
    assert k["closed_loop_radius"] < 1 and k["residual"] < 1e-12


def test_h2_norm_takes_python_control_systems_unchanged():
    a = stable(3)
    b, c, d = RNG.normal(size=(3, 2)), RNG.normal(size=(1, 3)), np.array([[0.3, 0.0]])
    x = scipy.linalg.solve_discrete_lyapunov(a, b @ b.T)
    ref = np.sqrt(np.trace(c @ x @ c.T + d @ d.T))
    for sys in (control.ss(a, b, c, d, 0.01), fdcert.StateSpace(a, b, c, d, 0.01), control.ss(a, b, c, d, True)):
        assert abs(fdcert.h2_norm(sys) / ref - 1) < 1e-12


def test_bad_systems_are_refused_by_name():
    with pytest.raises(fdcert.FdcertError, match="discrete time"):
        fdcert.h2_norm(control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]))  # continuous
    with pytest.raises(fdcert.FdcertError, match="has no attribute 'A'"):
        fdcert.h2_norm(object())
    with pytest.raises(fdcert.FdcertError, match="not Schur stable"):
        fdcert.dlyap([[1.5]], [[1.0]])
    with pytest.raises(fdcert.FdcertError, match="B"):
        fdcert.h2_norm(fdcert.StateSpace([[0.5]], [[1.0, 2.0], [3.0, 4.0]], [[1.0]], [[0.0]], 0.1))
    with pytest.raises(fdcert.FdcertError, match="this has 3"):
        fdcert.dlyap(np.zeros((2, 2, 2)), np.eye(2))
