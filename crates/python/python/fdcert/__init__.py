"""fdcert: certify model-based fault detection and isolation from Python.

Exact or rigorously bounded false alarm, detection and failure probabilities,
computed by the fdcert Rust crates:

* Gaussian kernels over numpy arrays (broadcasting, float64): :func:`norm_sf`,
  :func:`prob_outside`, :func:`bvn_upper`, :func:`box_escape`, the Sidak bounds …
* systems: :func:`dlyap`, :func:`kalman_steady_state`, :func:`h2_norm`, taking
  numpy arrays or any object with ``A, B, C, D, dt`` (python-control's
  ``StateSpace`` works unchanged);
* every ``fdcert`` command as a function (:func:`analyze`, :func:`certify`,
  :func:`duplex`, :func:`worst_case`, :func:`false_alarm_bounds`,
  :func:`parity_design`, :func:`parity_evaluate`, :func:`kf_evaluate`,
  :func:`simulate`, :func:`merge`), taking the command's spec as a dict or a
  path and returning its JSON document as a dict whose numeric lists are numpy
  arrays, keys as in ``fdcert … --json``;
* :mod:`fdcert.dask`: shards, sweeps and validation campaigns on a Dask cluster.

Bad input raises :class:`FdcertError` (a ``ValueError``) with the one-line
message of the command line tool.  The GIL is released while fdcert computes.

>>> import fdcert
>>> float(fdcert.norm_sf(10.0))
7.619853024160525e-24
"""

from __future__ import annotations

import json
import math
import os
from typing import Any, Iterable, Mapping, Sequence

import numpy as np

from . import _fdcert
from ._fdcert import FdcertError

__all__ = [
    "FdcertError",
    "StateSpace",
    "erf",
    "erfc",
    "norm_pdf",
    "norm_cdf",
    "norm_sf",
    "ln_norm_sf",
    "prob_outside",
    "prob_inside",
    "bvn_upper",
    "box_escape",
    "box_stay",
    "box3_escape",
    "sidak_bound",
    "extended_sidak_bound",
    "third_order_sidak_bound",
    "ar1_false_alarm",
    "dlyap",
    "kalman_steady_state",
    "h2_norm",
    "analyze",
    "certify",
    "duplex",
    "worst_case",
    "false_alarm_bounds",
    "parity_design",
    "parity_evaluate",
    "kf_evaluate",
    "simulate",
    "merge",
    "run",
]

# --------------------------------------------------------------------------------------------
# Gaussian kernels


def _broadcast(args: Sequence[Any]) -> tuple[tuple[int, ...], list[np.ndarray]]:
    """The broadcast shape, and each argument as a contiguous 1-D float64 array
    of one element (a scalar, broadcast by the kernel) or of the shape's size."""
    arrays = [np.asarray(a, dtype=np.float64) for a in args]
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    flat = [
        a.reshape(1) if a.size == 1 else np.ascontiguousarray(np.broadcast_to(a, shape)).reshape(-1)
        for a in arrays
    ]
    return shape, flat


def _elementwise(kernel, *args):
    shape, flat = _broadcast(args)
    return kernel(*flat).reshape(shape)[()]


def erf(x):
    """erf(x), elementwise; relative error below 1e-15 for every finite x; NaN in, NaN out.

    >>> float(erf(0.5))
    0.5204998778130465
    """
    return _elementwise(_fdcert.erf, x)


def erfc(x):
    """erfc(x), elementwise; relative error below 1e-15 wherever the result is a normal
    float (x below about 26.54), subnormal then 0 beyond.

    >>> abs(float(erfc(5.0)) / 1.53745979442803485019e-12 - 1) < 1e-15  # erfc(5), mpmath
    True
    """
    return _elementwise(_fdcert.erfc, x)


def norm_pdf(x):
    """The standard normal density, elementwise; relative error below 1e-15 for |x| up to 37.6.

    >>> float(norm_pdf(0.0))
    0.3989422804014327
    """
    return _elementwise(_fdcert.norm_pdf, x)


def norm_cdf(x):
    """Φ(x), elementwise, computed on the small side: relative error below 1e-14 for
    x above -37.5.

    >>> float(norm_cdf(-10.0))
    7.619853024160525e-24
    """
    return _elementwise(_fdcert.norm_cdf, x)


def norm_sf(x):
    """Q(x) = 1 - Φ(x), elementwise, tail-accurate: relative error below 1e-14 for x up
    to 37.5 (use :func:`ln_norm_sf` beyond).

    >>> float(norm_sf(10.0))
    7.619853024160525e-24
    """
    return _elementwise(_fdcert.norm_sf, x)


def ln_norm_sf(x):
    """ln Q(x), elementwise; relative error below 1e-14 for every finite x (no underflow).

    >>> round(float(ln_norm_sf(40.0)), 6)
    -804.608442
    """
    return _elementwise(_fdcert.ln_norm_sf, x)


def _interval(outside: bool, eps, mean, sd):
    eps_a, sd_a = np.asarray(eps, dtype=np.float64), np.asarray(sd, dtype=np.float64)
    if eps_a.ndim == 0 and sd_a.ndim == 0:
        # One threshold and one deviation: the batch kernel of the fault-chain sums.
        m = np.asarray(mean, dtype=np.float64)
        flat = np.ascontiguousarray(m).reshape(-1)
        return _fdcert.interval_batch(outside, float(eps_a), flat, float(sd_a)).reshape(m.shape)[()]
    kernel = _fdcert.prob_outside_each if outside else _fdcert.prob_inside_each
    return _elementwise(kernel, eps, mean, sd)


def prob_outside(eps, mean, sd):
    """P(|Z| > eps) for Z ~ N(mean, sd²), elementwise; relative error below 1e-13
    wherever the result is a normal float, down to 1e-300 and up to within 1e-16 of 1.
    With one ``eps`` and one ``sd`` it is the batch kernel of the fault-chain sums.

    >>> abs(float(prob_outside(3.0, 0.0, 1.0)) / 0.00269979606326018905330 - 1) < 1e-13  # 2 Q(3), mpmath
    True
    """
    return _interval(True, eps, mean, sd)


def prob_inside(eps, mean, sd):
    """P(|Z| <= eps) for Z ~ N(mean, sd²), elementwise; relative error below 1e-13
    wherever the result is a normal float.

    >>> float(prob_inside(3.0, 0.0, 1.0))
    0.9973002039367398
    """
    return _interval(False, eps, mean, sd)


def bvn_upper(h, k, rho):
    """P(X > h, Y > k) of a standard bivariate normal with correlation rho, elementwise;
    relative error below 1e-12 wherever the value is at least 1e-300, for |h|, |k| <= 38
    and |rho| <= 0.999999.

    >>> round(float(bvn_upper(0.0, 0.0, 0.5)), 12)
    0.333333333333
    """
    return _elementwise(_fdcert.bvn_upper, h, k, rho)


def box_escape(t, rho):
    """P(|X| <= t, |Y| > t) for two consecutive standardised residuals with lag-one
    correlation rho (inside the band, then outside), elementwise; relative error below
    1e-12 wherever the value is at least 1e-300, for 0 < t <= 38, |rho| <= 0.999999.

    >>> round(float(box_escape(2.0, 0.0) / (prob_inside(2.0, 0.0, 1.0) * prob_outside(2.0, 0.0, 1.0))), 12)
    1.0
    """
    return _elementwise(_fdcert.box_escape, t, rho)


def box_stay(t, rho):
    """P(|X| <= t, |Y| <= t) for two consecutive standardised residuals with lag-one
    correlation rho, elementwise; accuracy as :func:`box_escape`.

    >>> round(float(box_stay(3.0, 0.9)), 6)
    0.995821
    """
    return _elementwise(_fdcert.box_stay, t, rho)


def box3_escape(t, rho1, rho2):
    """P(|X1| <= t, |X2| <= t, |X3| > t) for three consecutive samples of a stationary
    standardised sequence with lag-one correlation rho1 and lag-two correlation rho2
    (two frames inside, then an alarm), elementwise; relative error below 1e-10 for
    1 <= t <= 10 and |rho1| <= 0.999; NaN where the correlations are not a covariance.

    >>> q = prob_inside(2.5, 0.0, 1.0)
    >>> round(float(box3_escape(2.5, 0.0, 0.0) / (q * q * prob_outside(2.5, 0.0, 1.0))), 12)
    1.0
    """
    return _elementwise(_fdcert.box3_escape, t, rho1, rho2)


def sidak_bound(p1, n):
    """The Sidak bound 1 - (1 - p1)^n on an n-frame false alarm probability, elementwise.

    >>> float(sidak_bound(1e-9, 360000))
    0.00035993520795523547
    """
    return _elementwise(_fdcert.sidak_bound, p1, n)


def extended_sidak_bound(beta0, beta1, threshold, n):
    """The extended Sidak bound of Hu & Seiler on the n-frame false alarm probability of
    a stationary Gaussian residual with variance beta0 and lag-one covariance beta1.

    >>> 0 < float(extended_sidak_bound(1.0, 0.5, 5.0, 360000)) < 1
    True
    """
    return _elementwise(_fdcert.extended_sidak_bound, beta0, beta1, threshold, n)


def third_order_sidak_bound(beta0, beta1, beta2, threshold, n):
    """The third-order Sidak bound (lag-two covariance beta2 added), elementwise; at least
    as tight as the extended bound wherever the lag-two terms are known.

    >>> bool(third_order_sidak_bound(1.0, 0.5, 0.25, 5.0, 360000) <= extended_sidak_bound(1.0, 0.5, 5.0, 360000))
    True
    """
    return _elementwise(_fdcert.third_order_sidak_bound, beta0, beta1, beta2, threshold, n)


def ar1_false_alarm(beta0, beta1, threshold, n):
    """The exact n-frame false alarm probability of an AR(1) residual
    (|beta1/beta0| <= 0.999), elementwise; below the Sidak-type bounds, which hold for it.

    >>> bool(ar1_false_alarm(1.0, 0.5, 5.0, 360000) <= third_order_sidak_bound(1.0, 0.5, 0.25, 5.0, 360000))
    True
    """
    return _elementwise(_fdcert.ar1_false_alarm, beta0, beta1, threshold, n)


# --------------------------------------------------------------------------------------------
# Systems


class StateSpace:
    """A discrete-time system x⁺ = A x + B u, y = C x + D u with sample time dt > 0,
    for users without python-control (whose ``StateSpace`` is accepted as well)."""

    def __init__(self, A, B, C, D, dt: float):
        self.A, self.B, self.C, self.D = (np.atleast_2d(np.asarray(m, dtype=np.float64)) for m in (A, B, C, D))
        self.dt = dt

    def __repr__(self) -> str:
        return f"fdcert.StateSpace(states={self.A.shape[0]}, inputs={self.B.shape[1]}, outputs={self.C.shape[0]}, dt={self.dt})"


def _matrix(name: str, m) -> np.ndarray:
    a = np.asarray(m, dtype=np.float64)
    if a.ndim == 0:
        a = a.reshape(1, 1)
    if a.ndim != 2:
        raise FdcertError(f"{name}: a matrix has 2 dimensions, this has {a.ndim}")
    return np.ascontiguousarray(a)


def _system(sys) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """(A, B, C, D, dt) of any object with those attributes; dt must be a sample time."""
    try:
        a, b, c, d = sys.A, sys.B, sys.C, sys.D
    except AttributeError as e:
        raise FdcertError(f"system: {type(sys).__name__} has no attribute {e.name!r} (need A, B, C, D, dt)") from None
    dt = getattr(sys, "dt", None)
    if dt is True:  # python-control: discrete with an unspecified sample time
        dt = 1.0
    if dt is None or dt is False or dt == 0:
        raise FdcertError(f"system: dt = {dt!r}: fdcert works in discrete time; discretize it first (control.c2d(sys, Ts))")
    m = [_matrix(n, x) for n, x in zip("ABCD", (a, b, c, d))]
    return m[0], m[1], m[2], m[3], float(dt)


def dlyap(A, Q) -> np.ndarray:
    """X with X = A X Aᵀ + Q for a Schur-stable A (relative residual at rounding level).

    >>> dlyap([[0.5]], [[3.0]])
    array([[4.]])
    """
    return _fdcert.dlyap(_matrix("A", A), _matrix("Q", Q))


def kalman_steady_state(A, C, Q, R) -> dict:
    """The steady-state Kalman filter of x⁺ = A x + w (cov Q), y = C x + v (cov R):
    a dict with ``p`` (a-priori covariance), ``filter_gain``, ``predictor_gain``,
    ``innovation_covariance``, ``closed_loop_radius`` and the Riccati ``residual``.

    >>> k = kalman_steady_state([[0.9]], [[1.0]], [[1.0]], [[1.0]])
    >>> bool(k["closed_loop_radius"] < 1)
    True
    """
    return _fdcert.kalman_steady_state(*(_matrix(n, m) for n, m in zip("ACQR", (A, C, Q, R))))


def h2_norm(sys) -> float:
    """The H2 norm sqrt(trace(C X Cᵀ + D Dᵀ)), X = A X Aᵀ + B Bᵀ, of a discrete system
    (an :class:`StateSpace`, a python-control ``StateSpace`` with dt > 0, or any object
    with ``A, B, C, D, dt``).

    >>> round(h2_norm(StateSpace([[0.5]], [[1.0]], [[1.0]], [[0.0]], 0.01)) ** 2, 12)
    1.333333333333
    """
    return _fdcert.h2_norm(*_system(sys))


# --------------------------------------------------------------------------------------------
# Commands


def _jsonable(x, where: str = "spec"):
    """A spec as JSON-ready values: numpy arrays and scalars as lists and numbers, and
    any object with ``A, B, C, D, dt`` as the spec's ``{a, b, c, d, dt}`` table."""
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v, f"{where}.{k}") for k, v in x.items()}
    if all(hasattr(x, n) for n in "ABCD") and not isinstance(x, (str, bytes)):
        a, b, c, d, dt = _system(x)
        return {"a": a.tolist(), "b": b.tolist(), "c": c.tolist(), "d": d.tolist(), "dt": dt}
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, (list, tuple)):
        return [_jsonable(v, f"{where}[{i}]") for i, v in enumerate(x)]
    if isinstance(x, float) and not math.isfinite(x):
        raise FdcertError(f"{where} = {x}: must be finite")
    return x


def _spec_input(spec) -> tuple[str, list[tuple[str, str]]]:
    """The file argument for a spec and the inputs that hold its text: a dict as JSON
    text named ``<spec>``; a path as itself (read where the command runs)."""
    if isinstance(spec, Mapping):
        return "<spec>", [("<spec>", json.dumps(_jsonable(spec), allow_nan=False))]
    if isinstance(spec, (str, os.PathLike)):
        return os.fspath(spec), []
    raise FdcertError(f"spec: a dict or a path, not {type(spec).__name__}")


def _flags(options: Mapping[str, Any]) -> list[str]:
    """Keyword options as command line flags: ``f_over_sigma=3.5`` → ``--f-over-sigma 3.5``,
    ``True`` → the bare flag, ``None``/``False`` → nothing, sequences comma-joined."""
    out: list[str] = []
    for key, value in options.items():
        if value is None or value is False:
            continue
        flag = "--" + key.replace("_", "-")
        if value is True:
            out.append(flag)
        elif isinstance(value, (list, tuple, np.ndarray)):
            out += [flag, ",".join(_number(v) for v in value)]
        elif isinstance(value, (int, float, np.integer, np.floating)):
            out += [flag, _number(value)]
        else:
            out += [flag, os.fspath(value) if isinstance(value, os.PathLike) else str(value)]
    return out


def _number(v) -> str:
    """A number as the command line reads it back exactly (shortest round-trip form)."""
    if isinstance(v, (bool, np.bool_)):
        raise FdcertError(f"{v!r}: a number is expected")
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return repr(float(v))


def _arrays(x):
    """A JSON document with its numeric lists as numpy arrays (rectangular lists of
    lists as 2-D arrays); every float keeps its bits."""
    if isinstance(x, dict):
        return {k: _arrays(v) for k, v in x.items()}
    if isinstance(x, list):
        if x and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x):
            return np.array(x)
        if (
            x
            and all(isinstance(r, list) and r and len(r) == len(x[0]) for r in x)
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for r in x for v in r)
        ):
            return np.array(x)
        return [_arrays(v) for v in x]
    return x


def run(args: Sequence[str], inputs: Iterable[tuple[str, str]] = ()) -> dict | None:
    """Runs ``fdcert ARGS…`` in this process and returns its JSON document as a dict
    (numeric lists as numpy arrays), or None for a command without one.  A file
    argument equal to the name of one of ``inputs`` (name, text) reads that text.

    >>> run(["duplex", "--threshold", "5", "--json"])["n"]
    360000
    """
    text, _written = _fdcert.run([str(a) for a in args], [(str(n), str(t)) for n, t in inputs])
    return None if text is None else _arrays(json.loads(text))


def _document(args: Sequence[str], inputs: Iterable[tuple[str, str]] = ()) -> dict:
    """:func:`run` for a command that prints a document."""
    doc = run(args, inputs)
    if doc is None:
        raise RuntimeError(f"fdcert {' '.join(args[:2])} printed no document")
    return doc


def _command(words: Sequence[str], spec=None, json_flag: bool = True, **options) -> dict:
    args = list(words)
    inputs: list[tuple[str, str]] = []
    if spec is not None:
        name, inputs = _spec_input(spec)
        args.append(name)
    args += _flags(options)
    if json_flag:
        args.append("--json")
    return _document(args, inputs)


def analyze(
    spec,
    *,
    at: Sequence[int] | None = None,
    shard: tuple[int, int] | None = None,
    out=None,
    validate: int | None = None,
    seed: int | None = None,
    **limits,
) -> dict:
    """``fdcert analyze``: the time-varying detection metrics of Wheeler, Seiler, Packard
    & Balas for a threshold detector under a Markov chain of fail-permanent components.

    ``spec`` is the analyze spec (dict or path; see examples/pitot.toml); ``at`` the
    steps to report instead of the spec's sampling; ``shard=(i, n)`` returns shard i of
    n as a partial document for :func:`merge`; ``validate=RUNS`` (and ``seed``) adds a
    Monte Carlo check of every metric (``doc["validation"]``).  Components may be
    intermittent (``intermittent = {p_off, p_on}``, examples/intermittent.toml).  Keys as
    ``fdcert analyze --json``.  ``limits``: ``max_work``, ``max_memory_gib``.

    >>> doc = analyze("examples/pitot.toml", at=[0, 600])   # run from the repository's root
    >>> doc["thresholds"][0]["p_tp"]
    array([0.00000000e+00, 8.33365331e-05])
    >>> analyze("examples/persistence.toml", validate=2000, seed=5)["validation"]["agrees"]
    True
    """
    if shard is not None:
        i, n = shard
        return _command(["analyze"], spec, json_flag=False, at=at, shard=f"{int(i)}/{int(n)}", **limits)
    return _command(["analyze"], spec, at=at, out=out, validate=validate, seed=seed, **limits)


def merge(parts: Sequence[Any], *, out=None) -> dict:
    """``fdcert merge``: the document of a sharded run from its partial documents
    (of ``analyze(spec, shard=(i, n))`` or ``certify(spec, validate=N, shard=(i, n))``;
    dicts, JSON text or paths, in any order), bit for bit the unsharded run's.

    >>> parts = [analyze("examples/pitot.toml", at=[600], shard=(i, 2)) for i in (1, 0)]
    >>> merge(parts)["thresholds"][0]["p_tp"] == analyze("examples/pitot.toml", at=[600])["thresholds"][0]["p_tp"]
    array([ True])
    """
    args, inputs = ["merge"], []
    for i, p in enumerate(parts):
        if isinstance(p, (str, os.PathLike)) and not str(p).lstrip().startswith("{"):
            args.append(os.fspath(p))
            continue
        name = f"<part {i}>"
        text = p if isinstance(p, str) else json.dumps(_lists(p), allow_nan=False)
        args.append(name)
        inputs.append((name, text))
    args += _flags({"out": out}) + ["--json"]
    return _document(args, inputs)


def _lists(x):
    """The inverse of the numpy conversion: arrays back to lists, for JSON."""
    if isinstance(x, dict):
        return {k: _lists(v) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, list):
        return [_lists(v) for v in x]
    return x


def certify(
    spec,
    *,
    validate: int | None = None,
    seed: int | None = None,
    validate_rel: float | None = None,
    shard: tuple[int, int] | None = None,
    out=None,
    **limits,
) -> dict:
    """``fdcert certify``: from a residual generator, its fault, a threshold test and a
    duplex architecture to the failure probability per hour (Hu & Seiler 2015), every
    number labelled exact, upper bound or estimate and bracketed: ``lower`` and ``upper``
    of ``false_alarm`` and ``missed_detection``, ``p_system_lower`` and ``p_system_upper``,
    and the verdict (meets, fails, undecided) judged on the bracket.  ``validate=N`` adds
    an importance sampling check with at most N samples per estimator (``seed``,
    ``validate_rel``); with ``shard=(i, n)`` only shard i of n of its batches, as a
    partial document for :func:`merge`.

    >>> certify("examples/certify_iid.toml")["verdict"]["verdict"]
    'meets'
    >>> r = certify("examples/certify_ar1.toml")
    >>> r["p_system_lower"] <= r["p_system"] <= r["p_system_upper"]
    True
    """
    if shard is not None:
        i, n = shard
        return _command(["certify"], spec, json_flag=False, validate=validate, seed=seed, shard=f"{int(i)}/{int(n)}", **limits)
    return _command(["certify"], spec, validate=validate, seed=seed, validate_rel=validate_rel, out=out, **limits)


def duplex(*, out=None, **options) -> dict:
    """``fdcert duplex``: the failure probability per window of the duplex actuator
    system of Hu & Seiler 2015 switched by a threshold test.  Options as the command's
    flags: ``mtbf_hours``, ``backup_mtbf_hours``, ``rate_hz``, ``n0``, ``hours``,
    ``f_over_sigma``, ``threshold`` (or ``optimize=True``), ``inspection_interval_flights``
    (the average per flight hour over that many flights, latent backup failures carried
    from flight to flight), ``intermittent=(p_off, p_on)`` and ``backup_intermittent``
    (a failure that turns dormant and bad again; needs ``threshold``), and the others of
    ``fdcert duplex --help``.

    >>> round(duplex(f_over_sigma=3.5, threshold=5.03)["p_system"], 10)
    0.0004116712
    >>> doc = duplex(threshold=5.03, inspection_interval_flights=100)
    >>> round(doc["inspection_interval"]["average_per_flight_hour"], 8)
    0.00119138
    >>> round(duplex(threshold=5.03, intermittent=(0.05, 0.025))["p_system"], 8)
    0.00031412
    """
    return _command(["duplex"], out=out, **options)


def worst_case(
    spec,
    *,
    grid_points: int | None = None,
    envelope_tol: float | None = None,
    third_order: bool = False,
    validate: int | None = None,
    seed: int | None = None,
    out=None,
) -> dict:
    """``fdcert false-alarm worst-case``: the worst-case false alarm probability of an
    uncertain system (Hu & Seiler): per-Δ bounds, the gridded worst case and the
    spectral-envelope bound (for any number of uncertain parameters);
    ``third_order=True`` adds the third-order bound at every grid point and its gridded
    worst case; ``validate=SAMPLES`` (and ``seed``) an importance-sampling estimate at
    the worst grid point.

    >>> doc = worst_case("examples/aileron.toml", grid_points=11)
    >>> bool(doc["worst"]["extended_sidak"] <= doc["worst"]["sidak"])
    True
    >>> two = worst_case("examples/two_parameter.toml", grid_points=5, validate=2000)
    >>> bool(two["alpha_n2"] >= two["worst"]["extended_sidak"]), two["validation"]["bound_above_interval_low"]
    (True, True)
    """
    return _command(
        ["false-alarm", "worst-case"],
        spec,
        grid_points=grid_points,
        envelope_tol=envelope_tol,
        third_order=third_order,
        validate=validate,
        seed=seed,
        out=out,
    )


def false_alarm_bounds(*, beta0: float, beta1: float, threshold: float, frames: int, beta2: float | None = None, ar1: bool = False) -> dict:
    """``fdcert false-alarm bounds``: the Sidak, extended Sidak (and with ``beta2`` the
    third-order) bounds for one stationary residual, and with ``ar1=True`` the exact
    AR(1) probability.

    >>> false_alarm_bounds(beta0=1, beta1=0.5, threshold=4, frames=1000)["extended_sidak"] > 0
    True
    """
    return _command(
        ["false-alarm", "bounds"], beta0=beta0, beta1=beta1, threshold=threshold, frames=frames, beta2=beta2, ar1=ar1
    )


def parity_design(spec, *, out=None) -> dict:
    """``fdcert parity design``: robust parity relations of an uncertain model (program
    DESIGN of Weiss, Pattipati, Willsky, Eterno & Crawford 1985).

    >>> sorted(parity_design("examples/f100_design.toml"))
    ['checks', 'ensemble', 'orders', 'title']

    With ``method = "frequency-sampled"`` and a ``[design.weighting]`` filter W(z) on the
    outputs, the document names the weighting (its states and W(1)):

    >>> parity_design("examples/parity_frequency.toml")["weighting"]["states"]
    3
    """
    return _command(["parity", "design"], spec, out=out)


def parity_evaluate(spec, *, out=None) -> dict:
    """``fdcert parity evaluate``: separability of sensor-bias failures in parity
    residuals (program PARCEV of Weiss et al. 1985).

    >>> "bhattacharyya" in parity_evaluate("examples/f100_design.toml")
    True
    """
    return _command(["parity", "evaluate"], spec, out=out)


def kf_evaluate(spec, *, out=None) -> dict:
    """``fdcert kf evaluate``: separability of sensor-bias failures in the residuals of
    a nominal Kalman filter under model error (program KFRES of Weiss et al. 1985).

    >>> "gain" in kf_evaluate("examples/f100_kf.toml")
    True
    """
    return _command(["kf", "evaluate"], spec, out=out)


def simulate(spec, *, out=None) -> dict:
    """``fdcert simulate``: plant, parity and Kalman-filter residuals, the WSSR/SPRT
    logic with bias failures, and the accommodation bank the logic switches (program
    SIMULATE of Weiss et al. 1985, with its Appendix B).

    >>> doc = simulate("examples/f100_simulate.toml")
    >>> [(e["event"], e["time"]) for e in doc["events"]]
    [('triggered', 1.0), ('isolated', 1.62)]
    >>> len(doc["accommodation"]["errors"]) == len(doc["time"])
    True
    """
    return _command(["simulate"], spec, out=out)
