#!/usr/bin/env python3
"""Reference values ("brackets") for fdcert's lower and upper bounds on two probabilities.

Written independently of the fdcert code (only numpy and scipy; the TOML specs in examples/ and
the conventions of docs/certify.md are read, nothing else of the repository).

    python3 testdata/gen/brackets.py            # writes testdata/certify/brackets.json

What it computes
----------------
A scalar residual r_k, the output of a stable linear state-space system
    x+ = A x + B w,   r = C x + D w    (w unit white noise, x stationary at frame 1),
is a stationary zero-mean Gaussian sequence with autocovariances beta_d = E[r_0 r_d]:
    P = A P A' + B B' (scipy.linalg.solve_discrete_lyapunov), beta_0 = C P C' + D D',
    beta_d = C A^(d-1) (A P C' + B D')  for d >= 1.
1. "union": the N-step false alarm FA = P(max_{1<=i<=N} |r_i| > H).
2. "box": the box probability MD = P(|n_i + mu_i| <= H for i = 0..N0-1), n ~ N(0, Sigma),
   Sigma_ij = beta_|i-j|, mu the fault's residual response from the zero state.
3. "examples": both quantities for the certify specs in examples/ (N = round(hours*3600*rate_hz),
   N0 = timing.n0, H = decision.threshold or, with optimize = true, H = k*sigma, k = 4.5..6.0).
   Fault convention (docs/certify.md): bias f_i = size, ramp f_i = slope*(i+1), i = 0 the failure
   frame; mu_i = response of r to f from the zero state (mu_0 = D_f f_0).  The residual is the
   single output of [residual]; its inputs are the unit white noises first and the fault last.
   The false alarm is that of the stationary residual over frames 1..N; the missed detection is
   M(1), the box of the N0 faulty frames.  examples/certify_descriptor.toml (a descriptor
   system) and examples/windowed_lr.toml (an `analyze` spec, no [timing]) are skipped; the
   window-mean residual of windowed_lr.toml appears as generic union/box cases instead.

The generic cases: random stable systems of orders 1 to 4 in real modal form (poles of modulus
0.2..0.97, complex pairs, negative real poles), with and without direct noise, 1 or 2 noise
inputs; AR(1) residuals with poles 0.99, 0.97, -0.95; window means (delay line) of white and
AR(1) noise.  Union thresholds H = sigma * isf(target / (2N)) for targets N p1 from 1e-8 to 0.6.
Box means: the bias or ramp response of a random unit-DC-gain first- or second-order fault filter
(or of the system's own fault channel), scaled to a final level of 3..9 sigma; H either given or
found by a deterministic bisection on a quick GHK estimate so that MD is near a target
(1e-9 .. 0.8); the estimate itself is then made afresh with its own seed.

How
---
FA, the union (mixture) importance-sampling estimator (Adler, Blanchet & Liu 2008):
p1 = P(|r_1| > H) = 2 Phi(-H/sigma).  Draw J uniform in 1..N, r_J from N(0, beta_0) given
|r_J| > H (sign +/- with probability 1/2, |r_J| = sigma * isf(U * sf(H/sigma)), U uniform: exact
inverse survival function in the tail), the other frames from their law given r_J by the exact
trick r = z + beta_|j-J|/beta_0 (r_J - z_J), z an independent stationary path; C = #{j: |r_j| > H}
>= 1 and Y = N p1 / C.  E[Y] = FA exactly (sum_i P(A_i) E_i[1/C] = E[1{C>=1}]), 0 < Y <= N p1.
The stationary path z is simulated exactly: x_1 ~ N(0, P) (symmetric square root of P), the free
response C A^k x_1 plus the zero-state response of every noise input through its transfer
function (scipy.signal.ss2tf + lfilter, checked against C A^(k-1) B to 1e-11 relative to beta_0);
the free response is dropped once |C A^k| < 1e-200 |C|.  For paths longer than 20000 frames a
system with several noise inputs is replaced by its steady-state Kalman innovations model
(scipy.linalg.solve_discrete_are; one noise input, autocovariances checked equal to 1e-11 beta_0
over 3000 lags), which has the same Gaussian law and is twice as fast to simulate.  In whole
paths longer than 20000 frames the conditioning correction beta_|j-J|/beta_0 (r_J - z_J) is
applied only within W of J (beyond it the correction is below 1e-13 |r_J - z_J|).
For long horizons with short memory (the examples, N = 360000) the path may be simulated only on
the window J-W..J+W, W the last lag with |beta_d| >= 1e-13 beta_0 ("local window"); counting only
the window's exceedances can only raise Y, by at most N p1 * P(some exceedance outside the window),
and P(exceedance outside) <= (N-1) p1 (1 + 1e-9) (a frame further than W from J has its conditional
mean shifted by less than 1e-13 |r_J| and its variance lowered by < 1e-26).  So
FA in [E[Y_w] - (N p1)^2 (1 + 1e-9), E[Y_w]]: the CI's lower end is lowered by that allowance
(relative allowance ~ N p1, used only where N p1 <= 2e-3; otherwise the whole path is simulated).
Where N p1 > 1.2 (the alarm is almost sure) plain Monte Carlo of whole paths is used instead
(its relative error is smaller there).

MD, three unbiased estimators; each is run on a pilot batch (its own seed) and the one with the
smallest coefficient of variation is used for the main run (fresh seed), so the estimate stays
unbiased:
  (a) GHK (sequential conditional sampling with the Cholesky factor L of Sigma) untilted;
  (b) GHK tilted to the dominating point: each standardised frame drawn from N(eta_k, 1)
      truncated to its band given the previous frames, eta = L^-1 x*, weight
      prod_k [Phi(b_k - eta_k) - Phi(a_k - eta_k)] exp(eta_k^2/2 - z_k eta_k);
  (c) mean-shift importance sampling n ~ N(x*, Sigma), weight
      exp(-x*' Sigma^-1 n + x*' Sigma^-1 x*/2) 1{box} (bounded by exp(-x*'Sigma^-1 x*/2) on the box
      since x* minimises the quadratic over the convex box).
  x* = argmin x' Sigma^-1 x over the box {-H - mu_i <= x_i <= H - mu_i}, computed by
  scipy.optimize.lsq_linear on the whitened problem min |L^-1 x|^2 with bounds on x.
Independent-frame cases use the same estimators (GHK untilted is then exact with zero variance).

Confidence intervals (95 %)
---------------------------
Every estimate is the sample mean of n i.i.d. bounded weights; the CI is mean +/- 1.96 s/sqrt(n)
(s the sample standard deviation), intersected with what is known for sure (FA in [p1, min(1, N p1)],
MD in [0, 1]), then widened by the local-window allowance where that is used.  For the union
estimator, when fewer than 100 of the n samples have C >= 2 the CLT interval is not trusted and a
Clopper-Pearson interval is used instead: Y = N p1 (1 - D), D = 1 - 1/C is 0 when C = 1 and in
[1/2, 1) when C >= 2, so E[Y] is in [N p1 (1 - pi_U), N p1 (1 - pi_L / 2)], [pi_L, pi_U] the exact
95 % interval for pi = P(C >= 2) from the count (this also covers the zero-variance case).
A 1e-12 relative allowance for floating-point rounding is added to every interval.
For plain Monte Carlo of FA the Clopper-Pearson interval of the alarm count is used.
A zero-variance box estimate (independent frames, untilted GHK: every weight is the exact
product) gets the interval value * (1 -/+ 1e-10); the closed forms used for
examples/certify_iid.toml get value * (1 -/+ 1e-12).

Randomness: numpy PCG64 with fixed seeds (one SeedSequence per case and stage), so the output is
the same for any number of worker processes.  Runs in about 4.5 minutes on 2 cores.

Checks (printed, not written to the JSON): independent-frame cases against 1 - (1 - p1)^N and
prod P(|n_i + mu_i| <= H); N = 2 false alarms against scipy.stats.multivariate_normal.cdf by
inclusion-exclusion and against a 1-D quadrature of P(|r_1| > H, |r_2| > H); a moderate box
probability against multivariate_normal.cdf; every AR(1) false alarm (union cases with one state
and D = 0, and examples/certify_ar1.toml) against a Gauss-Legendre Nystrom iteration of the
alarm-free density (400 and 800 nodes).

Sample sizes: each estimator runs in batches until its 95 % half-width is at most 0.8 % (0.4 % for
the examples) of the estimate after a minimum number of samples, or a maximum is reached (8000
whole paths for the N = 360000 examples that need whole paths); no time limits, so the output does
not depend on the machine.
"""

import json
import math
import os
import sys
import time
import tomllib
from multiprocessing import Pool

import numpy as np
from scipy import integrate, linalg, optimize, signal, special, stats

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
OUT = os.path.join(ROOT, "testdata", "certify", "brackets.json")
Z95 = 1.959963984540054
REL_ROUND = 1e-12
WINDOW_TOL = 1e-13

# ----------------------------------------------------------------------------- systems


class System:
    """x+ = A x + B w + Bf f, r = C x + D w + Df f (scalar r, unit white noise w)."""

    def __init__(self, A, B, C, D, Bf=None, Df=0.0):
        self.A = np.atleast_2d(np.asarray(A, float))
        n = self.A.shape[0]
        self.B = np.asarray(B, float).reshape(n, -1)
        self.C = np.asarray(C, float).reshape(1, n)
        self.D = np.asarray(D, float).reshape(1, -1)
        assert self.B.shape[1] == self.D.shape[1]
        self.Bf = np.zeros((n, 1)) if Bf is None else np.asarray(Bf, float).reshape(n, 1)
        self.Df = float(Df)
        rho = max(abs(np.linalg.eigvals(self.A))) if n else 0.0
        assert rho < 1.0, "unstable"
        self.rho = rho
        self._P = None

    @property
    def n(self):
        return self.A.shape[0]

    def P(self):
        if self._P is None:
            P = linalg.solve_discrete_lyapunov(self.A, self.B @ self.B.T)
            self._P = (P + P.T) / 2
        return self._P

    def beta(self, L):
        """beta_0 .. beta_{L-1}."""
        P = self.P()
        out = np.empty(L)
        out[0] = (self.C @ P @ self.C.T + self.D @ self.D.T)[0, 0]
        v = self.A @ P @ self.C.T + self.B @ self.D.T
        for d in range(1, L):
            out[d] = (self.C @ v)[0, 0]
            v = self.A @ v
        return out

    def fault_means(self, n0, kind, size):
        x = np.zeros((self.n, 1))
        mu = np.empty(n0)
        for i in range(n0):
            f = size if kind == "bias" else size * (i + 1)
            mu[i] = (self.C @ x)[0, 0] + self.Df * f
            x = self.A @ x + self.Bf * f
        return mu

    def window_mean(self, w):
        """The residual b_k = mean of r_k .. r_{k-w+1}: a delay line of w-1 past residuals."""
        if w == 1:
            return self
        n, m = self.n, self.B.shape[1]
        # state: [x; r_{k-1}; ...; r_{k-w+1}]
        N = n + w - 1
        A = np.zeros((N, N))
        B = np.zeros((N, m))
        Bf = np.zeros((N, 1))
        A[:n, :n] = self.A
        B[:n] = self.B
        Bf[:n] = self.Bf
        A[n, :n] = self.C[0]
        B[n] = self.D[0]
        Bf[n, 0] = self.Df
        for j in range(1, w - 1):
            A[n + j, n + j - 1] = 1.0
        C = np.zeros((1, N))
        C[0, :n] = self.C[0] / w
        C[0, n:] = 1.0 / w
        D = self.D / w
        return System(A, B, C, D, Bf, self.Df / w)


def significant_lag(beta, tol=WINDOW_TOL):
    big = np.nonzero(np.abs(beta) >= tol * beta[0])[0]
    return int(big[-1])


def innovations_form(sys_):
    """The steady-state Kalman predictor's innovations model x+ = A x + K e, r = C x + e,
    e ~ N(0, Re): one noise input with the same autocovariances (checked), or None."""
    A, B, C, D = sys_.A, sys_.B, sys_.C, sys_.D
    if B.shape[1] == 1:
        return None
    Q, R, S = B @ B.T, D @ D.T, B @ D.T
    if R[0, 0] <= 1e-12 * max(1.0, np.max(np.abs(Q))):
        return None
    try:
        X = linalg.solve_discrete_are(A.T, C.T, Q, R, s=S)
    except Exception:
        return None
    Re = (C @ X @ C.T + R)[0, 0]
    K = (A @ X @ C.T + S) / Re
    inn = System(A, K * math.sqrt(Re), C, [[math.sqrt(Re)]])
    b1, b2 = sys_.beta(3000), inn.beta(3000)
    if np.max(np.abs(b1 - b2)) > 1e-11 * b1[0]:
        return None
    return inn


class PathSampler:
    """Exact stationary paths r_1..r_L of a System (S paths at a time, shape S x L)."""

    def __init__(self, sys_, L, innov=False):
        if innov:
            inn = innovations_form(sys_)
            if inn is not None:
                sys_ = inn
        self.sys = sys_
        self.L = L
        A, C = sys_.A, sys_.C
        n = sys_.n
        self.tfs = []
        for j in range(sys_.B.shape[1]):
            num, den = signal.ss2tf(A, sys_.B[:, [j]], C, sys_.D[:, [j]])
            self.tfs.append((np.atleast_1d(num[0]), np.atleast_1d(den)))
        # check the impulse responses
        K = min(L, 400)
        imp = np.zeros(K)
        imp[0] = 1.0
        scale = math.sqrt(sys_.beta(1)[0])
        for j, (num, den) in enumerate(self.tfs):
            h = signal.lfilter(num, den, imp)
            ref = np.empty(K)
            ref[0] = sys_.D[0, j]
            v = sys_.B[:, [j]]
            for k in range(1, K):
                ref[k] = (C @ v)[0, 0]
                v = A @ v
            err = np.max(np.abs(h - ref))
            assert err <= 1e-11 * max(scale, 1e-300) + 1e-300, ("ss2tf check", err)
        # free response C A^k, k = 0..K-1, stopped once |C A^k| < 1e-200 |C| (the rest is below
        # 1e-200 of the residual's scale: zero in double precision for every practical purpose)
        rows = []
        row = C.copy()
        c0 = max(np.max(np.abs(C)), 1e-300)
        for k in range(L):
            rows.append(row[0].copy())
            row = row @ A
            if not np.any(np.abs(row) > 1e-200 * c0):
                break
        self.G = np.array(rows)
        w, V = np.linalg.eigh(sys_.P())
        self.Psqrt = V * np.sqrt(np.clip(w, 0.0, None))

    def sample(self, rng, S):
        L = self.L
        x1 = self.Psqrt @ rng.standard_normal((self.sys.n, S))
        z = np.zeros((S, L))
        K = self.G.shape[0]
        z[:, :K] = (self.G @ x1).T
        for num, den in self.tfs:
            if np.all(num == 0):
                continue
            z += signal.lfilter(num, den, rng.standard_normal((S, L)), axis=1)
        return z


# ----------------------------------------------------------------------------- intervals


def clopper_pearson(k, n, alpha=0.05):
    lo = 0.0 if k == 0 else stats.beta.ppf(alpha / 2, k, n - k + 1)
    hi = 1.0 if k == n else stats.beta.ppf(1 - alpha / 2, k + 1, n - k)
    return lo, hi


class Acc:
    """Running mean / variance of weights (Welford over batches, compensated sums)."""

    def __init__(self):
        self.n = 0
        self.mean = 0.0
        self.m2 = 0.0
        self.extra = 0  # count of C >= 2 (union) or alarms (plain MC)

    def add(self, w):
        w = np.asarray(w, float)
        nb = w.size
        if nb == 0:
            return
        mb = float(np.mean(w))
        m2b = float(np.sum((w - mb) ** 2))
        n = self.n + nb
        d = mb - self.mean
        self.mean += d * nb / n
        self.m2 += m2b + d * d * self.n * nb / n
        self.n = n

    def sd(self):
        return math.sqrt(self.m2 / (self.n - 1)) if self.n > 1 else float("inf")

    def hw(self):
        return Z95 * self.sd() / math.sqrt(self.n)


# ----------------------------------------------------------------------------- false alarm


def tail_draw(rng, S, h):
    """|X| given |X| > h, X standard normal, with a random sign."""
    u = rng.random(S)
    t = stats.norm.isf(u * stats.norm.sf(h))
    t = np.maximum(t, h)
    s = np.where(rng.random(S) < 0.5, -1.0, 1.0)
    return s * t


def union_fa(sys_, H, N, seed, beta=None, target_rel=0.008, max_samples=200000,
             min_samples=20000, force_full=False):
    # stopping rule: n >= min_samples and the 95 % half-width <= target_rel * estimate, or
    # n >= max_samples (checked after each batch; deterministic, no time limits)
    """Returns dict value, ci_low, ci_high, method, note, diagnostics."""
    t0 = time.time()
    if beta is None:
        beta = sys_.beta(N)
    b0 = beta[0]
    sigma = math.sqrt(b0)
    h = H / sigma
    sf = stats.norm.sf(h)
    p1 = 2.0 * sf
    Np1 = N * p1
    W = significant_lag(beta[: max(N, 1)]) if N > 1 else 0
    # if beta was only computed on a shorter range, make sure the tail is gone
    windowed = (not force_full) and (2 * W + 1 < N) and (Np1 <= 2e-3)
    plain = (not windowed) and Np1 > 1.2
    ss = np.random.SeedSequence(seed)
    rng = np.random.default_rng(ss)
    if windowed:
        L = 2 * W + 1
    else:
        L = N
    sampler = PathSampler(sys_, L, innov=(L > 20000))
    acc = Acc()
    chunk = max(1, min(20000, int(4e6 // L)))
    if plain:
        nal = 0
        ntot = 0
        while True:
            z = sampler.sample(rng, chunk)
            nal += int(np.count_nonzero(np.max(np.abs(z), axis=1) > H))
            ntot += chunk
            lo, hi = clopper_pearson(nal, ntot)
            phat = nal / ntot
            if ((ntot >= min_samples and (hi - lo) / 2 <= target_rel * phat)
                    or ntot >= max_samples):
                break
        lo = max(lo * (1 - REL_ROUND), p1)
        hi = min(hi * (1 + REL_ROUND), 1.0, Np1)
        return dict(value=phat, ci_low=lo, ci_high=hi, n=ntot, W=W, Np1=Np1,
                    method=f"plain Monte Carlo of {ntot} exact stationary paths of all {N} frames "
                           f"(alarm count {nal}), Clopper-Pearson interval",
                    secs=time.time() - t0)
    rho_full = beta[:L] / b0 if not windowed else beta[: W + 1] / b0
    nC2 = 0
    while True:
        S = chunk
        z = sampler.sample(rng, S)
        J = rng.integers(0, N, S)  # frame index 0..N-1
        rJ = sigma * tail_draw(rng, S, h)
        if windowed:
            pos = np.full(S, W)
            offs = np.arange(L) - W
            absd = np.abs(offs)
            rho = rho_full[absd][None, :]
            frame = J[:, None] + offs[None, :]
            valid = (frame >= 0) & (frame < N)
        else:
            pos = J
            valid = None
        zJ = z[np.arange(S), pos]
        if windowed or L <= 20000:
            if not windowed:
                absd = np.abs(np.arange(L)[None, :] - J[:, None])
                rho = rho_full[absd]
            r = z + rho * (rJ - zJ)[:, None]
        else:  # long full path: correct only within W of J (|beta_d| < 1e-13 beta_0 beyond)
            r = z
            for s_ in range(S):
                j0 = max(0, J[s_] - W)
                j1 = min(L, J[s_] + W + 1)
                r[s_, j0:j1] += rho_full[np.abs(np.arange(j0, j1) - J[s_])] * (rJ[s_] - zJ[s_])
        r[np.arange(S), pos] = rJ
        exc = np.abs(r) > H
        if valid is not None:
            exc &= valid
        C = np.count_nonzero(exc, axis=1)
        assert np.all(C >= 1)
        nC2 += int(np.count_nonzero(C >= 2))
        acc.add(Np1 / C)
        if ((acc.n >= min_samples and acc.hw() <= target_rel * acc.mean)
                or acc.n >= max_samples):
            break
    n = acc.n
    if nC2 >= 100:
        lo = acc.mean - acc.hw()
        hi = acc.mean + acc.hw()
        ci_kind = "CLT"
    else:
        piL, piU = clopper_pearson(nC2, n)
        lo = Np1 * (1 - piU)
        hi = Np1 * (1 - piL / 2)
        ci_kind = f"Clopper-Pearson on the {nC2} samples with C >= 2"
    allowance = 0.0
    if windowed:
        allowance = Np1 * (N - 1) * p1 * (1 + 1e-9)
        lo -= allowance
    val = acc.mean
    lo = max(lo * (1 - REL_ROUND), p1)
    hi = min(hi * (1 + REL_ROUND), 1.0, Np1)
    # Y <= N p1 for every sample, so the sample mean is <= N p1 up to rounding of the sum
    val = min(val, hi)
    lo = min(lo, val)
    if windowed:
        method = (f"union importance sampling, local window W = {W} (|beta_d| < 1e-13 beta_0 beyond), "
                  f"{n} samples, {ci_kind} 95% CI, lower end lowered by the window allowance "
                  f"(N p1)^2 = {allowance:.3e} (relative {allowance / val:.2e})")
    else:
        method = (f"union importance sampling over all {N} frames (exact stationary paths), "
                  f"{n} samples, {ci_kind} 95% CI")
    return dict(value=val, ci_low=lo, ci_high=hi, n=n, W=W, Np1=Np1, nC2=nC2, method=method,
                secs=time.time() - t0, cv=acc.sd() / acc.mean)


# ----------------------------------------------------------------------------- box


def log_phi_diff(a, b):
    """log(Phi(b) - Phi(a)) for a < b, accurate in both tails."""
    out = np.empty_like(a)
    right = a > 0
    left = b < 0
    mid = ~(right | left)
    if np.any(right):
        la = special.log_ndtr(-a[right])
        lb = special.log_ndtr(-b[right])
        out[right] = la + np.log1p(-np.exp(lb - la))
    if np.any(left):
        la = special.log_ndtr(a[left])
        lb = special.log_ndtr(b[left])
        out[left] = lb + np.log1p(-np.exp(la - lb))
    if np.any(mid):
        out[mid] = np.log(special.ndtr(b[mid]) - special.ndtr(a[mid]))
    return out


def trunc_draw(u, a, b):
    """Standard normal truncated to [a, b] by inversion (u uniform)."""
    x = np.empty_like(a)
    right = a > 0
    left = b < 0
    mid = ~(right | left)
    if np.any(right):
        sa = special.ndtr(-a[right])
        sb = special.ndtr(-b[right])
        x[right] = -special.ndtri(sb + u[right] * (sa - sb))
    if np.any(left):
        ca = special.ndtr(a[left])
        cb = special.ndtr(b[left])
        x[left] = special.ndtri(ca + u[left] * (cb - ca))
    if np.any(mid):
        ca = special.ndtr(a[mid])
        cb = special.ndtr(b[mid])
        x[mid] = special.ndtri(ca + u[mid] * (cb - ca))
    return np.clip(x, a, b)


class BoxProblem:
    def __init__(self, beta, mu, H):
        self.beta = np.asarray(beta, float)
        self.mu = np.asarray(mu, float)
        self.H = float(H)
        n0 = len(mu)
        self.Sig = linalg.toeplitz(self.beta[:n0])
        self.L = np.linalg.cholesky(self.Sig)
        self.lo = -self.H - self.mu
        self.hi = self.H - self.mu
        Linv = linalg.solve_triangular(self.L, np.eye(n0), lower=True)
        if np.all(self.lo <= 0) and np.all(self.hi >= 0):
            xs = np.zeros(n0)
        else:
            res = optimize.lsq_linear(Linv, np.zeros(n0), bounds=(self.lo, self.hi),
                                      method="bvls", tol=1e-15)
            xs = np.clip(res.x, self.lo, self.hi)
        self.xs = xs
        self.eta = Linv @ xs
        self.lam = linalg.cho_solve((self.L, True), xs)

    def ghk(self, rng, S, eta):
        n0 = len(self.mu)
        L = self.L
        z = np.zeros((S, n0))
        logw = np.zeros(S)
        for k in range(n0):
            m = z[:, :k] @ L[k, :k]
            a = (self.lo[k] - m) / L[k, k] - eta[k]
            b = (self.hi[k] - m) / L[k, k] - eta[k]
            logw += log_phi_diff(a, b)
            zk = trunc_draw(rng.random(S), a, b) + eta[k]
            z[:, k] = zk
            if eta[k] != 0.0:
                logw += 0.5 * eta[k] ** 2 - zk * eta[k]
        return np.exp(logw)

    def shift(self, rng, S):
        n0 = len(self.mu)
        x = self.xs[None, :] + rng.standard_normal((S, n0)) @ self.L.T
        inb = np.all((x >= self.lo) & (x <= self.hi), axis=1)
        logw = -x @ self.lam + 0.5 * self.xs @ self.lam
        return np.where(inb, np.exp(logw), 0.0)

    def run(self, method, rng, S):
        if method == "ghk":
            return self.ghk(rng, S, np.zeros(len(self.mu)))
        if method == "ghk-tilted":
            return self.ghk(rng, S, self.eta)
        return self.shift(rng, S)


METHOD_TEXT = {
    "ghk": "GHK sequential conditional sampling (untilted)",
    "ghk-tilted": "GHK sequential conditional sampling tilted to the dominating point x* "
                  "(eta = L^-1 x*)",
    "shift": "mean-shift importance sampling to the dominating point x*",
}


def box_prob(beta, mu, H, seed, target_rel=0.008, n_main=200000, n_max=2000000):
    t0 = time.time()
    bp = BoxProblem(beta, mu, H)
    ss = np.random.SeedSequence(seed)
    pilot_ss, main_ss = ss.spawn(2)
    pilot_children = pilot_ss.spawn(3)
    best = None
    for j, m in enumerate(["ghk", "ghk-tilted", "shift"]):
        if m != "ghk" and not np.any(bp.xs != 0):
            continue
        rng = np.random.default_rng(pilot_children[j])
        with np.errstate(all="ignore"):
            w = bp.run(m, rng, 20000)
        if not np.all(np.isfinite(w)) or np.mean(w) <= 0:
            continue
        cv = np.std(w) / np.mean(w)
        if best is None or cv < best[1]:
            best = (m, cv)
    m = best[0]
    rng = np.random.default_rng(main_ss)
    acc = Acc()
    while True:
        with np.errstate(all="ignore"):
            w = bp.run(m, rng, 50000)
        assert np.all(np.isfinite(w))
        acc.add(w)
        if acc.n >= n_main and (acc.hw() <= target_rel * acc.mean or acc.n >= n_max):
            break
    lo = max(0.0, (acc.mean - acc.hw()) * (1 - REL_ROUND))
    hi = min(1.0, (acc.mean + acc.hw()) * (1 + REL_ROUND))
    if acc.m2 == 0.0:  # zero-variance estimator (independent frames, untilted GHK)
        lo = acc.mean * (1 - 1e-10)
        hi = min(1.0, acc.mean * (1 + 1e-10))
    method = f"{METHOD_TEXT[m]}, {acc.n} samples, CLT 95% CI (pilot cv {best[1]:.3g})"
    return dict(value=acc.mean, ci_low=lo, ci_high=hi, n=acc.n, method=method,
                cv=(acc.sd() / acc.mean if acc.mean > 0 else float("inf")),
                secs=time.time() - t0, xs_norm2=float(bp.xs @ bp.lam))


# ----------------------------------------------------------------------------- case generation


def random_system(rng, order, direct, m=None, neg=False, complex_pair=None, rmin=0.2, rmax=0.97):
    """Random stable system in real modal form (block diagonal)."""
    if m is None:
        m = int(rng.integers(1, 3))
    blocks = []
    k = 0
    while k < order:
        cp = complex_pair if complex_pair is not None else (rng.random() < 0.5)
        if cp and order - k >= 2:
            r = rng.uniform(rmin, rmax)
            th = rng.uniform(0.15, 2.8)
            blocks.append(r * np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]]))
            k += 2
        else:
            r = rng.uniform(rmin, rmax)
            if neg or rng.random() < 0.3:
                r = -r
            blocks.append(np.array([[r]]))
            k += 1
    A = linalg.block_diag(*blocks)
    B = rng.standard_normal((order, m))
    C = rng.standard_normal((1, order))
    D = rng.standard_normal((1, m)) * (0.7 if direct else 0.0)
    Bf = rng.standard_normal((order, 1))
    Df = rng.standard_normal() * 0.5 if direct else 0.0
    return System(A, B, C, D, Bf, Df)


def white_window(w):
    return System([[0.0]], [[0.0]], [[0.0]], [[1.0]], [[0.0]], 1.0).window_mean(w)


def ar1_window(a, w, direct=0.0):
    return System([[a]], [[1.0]], [[1.0]], [[direct]], [[0.2]], 1.0).window_mean(w)


def union_cases():
    """(name, system, N, target N p1)."""
    rng = np.random.default_rng(20261224)
    cases = []
    specs = [
        # name, order, direct, neg, complex, N, target
        ("ar1_pos", 1, False, False, False, 3, 1e-8),
        ("ar1_neg_alternating", 1, False, True, False, 5, 1e-6),
        ("ar1_direct", 1, True, False, False, 10, 0.1),
        ("ar1_neg_direct", 1, True, True, False, 30, 0.3),
        ("ord2_complex", 2, False, False, True, 3, 0.3),
        ("ord2_complex_direct", 2, True, False, True, 5, 1e-4),
        ("ord2_real", 2, False, False, False, 10, 1e-7),
        ("ord2_real_direct", 2, True, False, False, 30, 1e-5),
        ("ord2_neg", 2, False, True, False, 100, 0.05),
        ("ord2_complex_b", 2, False, False, True, 100, 1e-3),
        ("ord3_mixed", 3, False, False, None, 10, 0.6),
        ("ord3_mixed_direct", 3, True, False, None, 30, 1e-2),
        ("ord3_neg_direct", 3, True, True, None, 100, 1e-6),
        ("ord3_mixed_b", 3, False, False, None, 1000, 0.02),
        ("ord3_direct_b", 3, True, False, None, 1000, 0.4),
        ("ord4_complex", 4, False, False, True, 5, 0.5),
        ("ord4_complex_direct", 4, True, False, True, 30, 3e-3),
        ("ord4_mixed", 4, False, False, None, 100, 0.2),
        ("ord4_mixed_direct", 4, True, False, None, 1000, 1e-4),
        ("ord4_neg_direct", 4, True, True, None, 1000, 1e-8),
        ("ord2_direct_long", 2, True, False, None, 10000, 0.1),
        ("ord3_long_rare", 3, False, False, None, 10000, 1e-5),
        ("ord1_direct_long_large", 1, True, False, False, 10000, 0.5),
    ]
    for name, order, direct, neg, cp, N, target in specs:
        s = random_system(rng, order, direct, neg=neg, complex_pair=cp)
        cases.append((name, s, N, target))
    # strongly correlated / slow poles
    cases.append(("ar1_slow_0.99", System([[0.99]], [[1.0]], [[1.0]], [[0.0]]), 100, 1e-3))
    cases.append(("ar1_slow_0.99_long", System([[0.99]], [[1.0]], [[1.0]], [[0.0]]), 10000, 0.3))
    cases.append(("ar1_slow_0.99_rare", System([[0.99]], [[1.0]], [[1.0]], [[0.0]]), 1000, 1e-7))
    cases.append(("ar1_0.97_direct", System([[0.97]], [[1.0]], [[1.0]], [[0.5]]), 1000, 0.3))
    cases.append(("ar1_neg_0.95", System([[-0.95]], [[1.0]], [[1.0]], [[0.0]]), 30, 1e-5))
    # window means
    cases.append(("window_mean_white_w5", white_window(5), 100, 1e-4))
    cases.append(("window_mean_white_w10", white_window(10), 1000, 0.2))
    cases.append(("window_mean_white_w3", white_window(3), 5, 1e-8))
    cases.append(("window_mean_ar1_0.8_w5", ar1_window(0.8, 5), 30, 0.05))
    cases.append(("window_mean_ar1_-0.6_w4", ar1_window(-0.6, 4, 0.5), 1000, 1e-6))
    cases.append(("window_mean_ar1_0.9_w5", ar1_window(0.9, 5), 10000, 1e-3))
    # the windowed_lr.toml residual (parallel model, e+ = 0.9 e + 0.2 v, r = e + 0.3 v), b = mean of 5
    wlr = System([[0.9]], [[0.2]], [[1.0]], [[0.3]], [[0.5]], 0.0).window_mean(5)
    cases.append(("windowed_lr_bhat_stationary", wlr, 200, None))
    # independent frames (exact check)
    cases.append(("iid_exact_check", System([[0.0]], [[0.0]], [[0.0]], [[1.3]]), 100, 1e-3))
    cases.append(("iid_exact_check_large", System([[0.0]], [[0.0]], [[0.0]], [[0.7]]), 30, 0.3))
    cases.append(("ar1_0.5_N3_large", System([[0.5]], [[1.0]], [[1.0]], [[0.0]]), 3, 0.1))
    cases.append(("ord2_complex_N3_rare", System([[0.6, -0.5], [0.5, 0.6]], [[1.0], [0.3]],
                                                 [[1.0, 0.0]], [[0.4]]), 3, 1e-6))
    out = []
    for name, s, N, target in cases:
        beta = s.beta(N)
        sigma = math.sqrt(beta[0])
        if target is None:
            H = 1.2
        else:
            H = float(sigma * stats.norm.isf(target / (2 * N)))
        out.append(dict(name=name, sys=s, N=N, H=H))
    return out


def fault_filter_response(rng, n0, kind, order):
    """Unit-DC-gain random stable fault filter (first or second order) applied to f_i = 1 (bias)
    or f_i = i + 1 (ramp), i = 0..n0-1, from the zero state."""
    if order == 1:
        p = rng.uniform(0.0, 0.9)
        delay = rng.random() < 0.5
        num, den = ([0.0, 1 - p] if delay else [1 - p, 0.0]), [1.0, -p]
    else:
        if rng.random() < 0.5:
            p1, p2 = rng.uniform(0.2, 0.9, 2)
            den = np.poly([p1, p2])
        else:
            r = rng.uniform(0.4, 0.85)
            th = rng.uniform(0.1, 0.6)
            den = np.array([1.0, -2 * r * math.cos(th), r * r])
        num = np.array([0.0, 1.0, 0.0]) * np.sum(den)
    f = np.ones(n0) if kind == "bias" else np.arange(1.0, n0 + 1.0)
    return signal.lfilter(num, den, f), (list(np.atleast_1d(num)), list(np.atleast_1d(den)))


def box_cases():
    rng = np.random.default_rng(77001)
    n0s = [2, 3, 5, 10, 20, 40]
    specs = []
    kinds = [("ord1", 1, False), ("ord1_direct", 1, True), ("ord2", 2, False), ("ord2_direct", 2, True),
             ("ord3", 3, True), ("ord4", 4, False), ("ord2_neg", 2, True)]
    combos = [  # (final level / sigma, target MD; H is then solved for): rare misses .. large misses
        (9.0, 1e-9), (8.0, 1e-7), (7.0, 1e-5), (6.5, 1e-3), (6.0, 0.03), (5.0, 0.3), (4.0, 0.8),
    ]
    idx = 0
    for name, order, direct in kinds:
        for rep in range(4):
            s = random_system(rng, order, direct, neg=(name == "ord2_neg"))
            n0 = n0s[idx % len(n0s)]
            lev, hs = combos[(idx * 5 + rep) % len(combos)]
            kind = "ramp" if (idx % 3 == 2) else "bias"
            ford = 1 + (idx % 2)
            specs.append((f"{name}_{rep}_{kind}", s, n0, kind, lev, hs, ford))
            idx += 1
    s99 = System([[0.99]], [[1.0]], [[1.0]], [[0.0]], [[0.05]], 0.0)
    s95 = System([[0.95]], [[1.0]], [[1.0]], [[0.3]], [[0.1]], 0.5)
    s97c = System([[0.97 * math.cos(0.2), -0.97 * math.sin(0.2)], [0.97 * math.sin(0.2), 0.97 * math.cos(0.2)]],
                  [[1.0], [0.0]], [[1.0, 0.5]], [[0.0]])
    wlr_act = System([[0.9]], [[0.2]], [[1.0]], [[0.3]], [[0.5]], 0.0).window_mean(5)
    wlr_sen = System([[0.9]], [[0.2]], [[1.0]], [[0.3]], [[0.0]], 1.0).window_mean(5)
    specs += [
        # the system's own fault channel ("own") or a random fault filter (order 1 or 2)
        ("ar1_0.99_own_bias_rare", s99, 40, "bias", 9.0, 1e-8, "own"),
        ("ar1_0.99_own_bias_inside", s99, 20, "bias", 3.0, 4.0, "own"),
        ("ar1_0.99_filter_ramp", s99, 40, "ramp", 6.0, 4.0, 2),
        ("ar1_0.95_direct_own_bias", s95, 10, "bias", 6.0, 4.5, "own"),
        ("ar1_0.95_direct_own_ramp_inside", s95, 40, "ramp", 2.5, 4.0, "own"),
        ("ord2_0.97_complex_bias", s97c, 20, "bias", 8.0, 1e-6, 2),
        ("ord2_0.97_complex_ramp_inside", s97c, 40, "ramp", 3.5, 4.5, 1),
        ("window_mean_white_w5_own_bias", white_window(5), 10, "bias", 6.0, 4.0, "own"),
        ("window_mean_ar1_0.8_w5_own_ramp", ar1_window(0.8, 5), 20, "ramp", 5.5, 4.5, "own"),
        ("windowed_lr_bhat_actuator_bias", wlr_act, 10, "bias", None, None, "own"),
        ("windowed_lr_bhat_sensor_bias", wlr_sen, 10, "bias", None, None, "own"),
        ("iid_exact_check", System([[0.0]], [[0.0]], [[0.0]], [[1.0]], [[0.0]], 1.0), 10, "bias", 7.0, 1e-6, 1),
        ("iid_exact_check_ramp", System([[0.0]], [[0.0]], [[0.0]], [[2.0]], [[0.0]], 1.0), 5, "ramp", 4.0, 4.5,
         "own"),
    ]
    out = []
    for name, s, n0, kind, lev, hs, ford in specs:
        beta = s.beta(n0)
        sigma = math.sqrt(beta[0])
        if lev is None:  # the windowed_lr.toml biases: actuator 0.8 (f1), sensor 0.7 (f2), eps = 1.2
            size = 0.8 if "actuator" in name else 0.7
            mu = s.fault_means(n0, kind, size)
            H = 1.2
            how = f"through the system's fault channel, {kind} of size {size!r}"
        else:
            if ford == "own":
                unit = s.fault_means(n0, kind, 1.0)
                how = f"through the system's fault channel, {kind}"
            else:
                unit, (num, den) = fault_filter_response(rng, n0, kind, ford)
                how = (f"{kind} through a unit-DC-gain fault filter num = {[float(x) for x in num]}, "
                       f"den = {[float(x) for x in den]} (lfilter), scaled")
            size = lev * sigma / unit[-1]
            mu = unit * size
            if hs >= 1.0:
                H = hs * sigma
                how += f" to a final mean of {lev} sigma (H = {hs} sigma)"
            else:
                H = None  # solved for in the worker: MD(H) = target (approximately)
                how += f" to a final mean of {lev} sigma (H solved for MD about {hs:g})"
        out.append(dict(name=name, beta=beta, mu=mu, H=H, target=hs, kind=kind, size=float(size), how=how))
    return out


# ----------------------------------------------------------------------------- examples


def load_residual(path):
    with open(path, "rb") as f:
        spec = tomllib.load(f)
    res = spec.get("residual")
    if res is None or "e" in res or "timing" not in spec or "fault" not in spec:
        return spec, None
    a = np.array(res["a"], float)
    b = np.array(res["b"], float)
    c = np.array(res["c"], float)
    d = np.array(res["d"], float)
    if c.shape[0] != 1:
        return spec, None
    s = System(a, b[:, :-1], c, d[:, :-1], b[:, -1:], d[0, -1])
    return spec, s


def example_jobs():
    names = ["guide_actuator", "guide_actuator_relaxed", "certify_iid", "certify_ar1",
             "certify_descriptor", "windowed_lr"]
    jobs = []
    skipped = {}
    for nm in names:
        path = os.path.join(ROOT, "examples", nm + ".toml")
        spec, s = load_residual(path)
        if s is None:
            if "residual" in spec and "e" in spec["residual"]:
                skipped[nm] = ("a descriptor [residual] (E x+ = A x + B u), not a plain state-space one "
                               "(it is certify_ar1.toml's residual rewritten)")
            else:
                skipped[nm] = ("an `fdcert analyze` spec (plant-filter model started from x0 = 0, two fault "
                               "components, horizon 200, no [timing]/n0), not a certify spec; its window-mean "
                               "residual is used instead in the union case windowed_lr_bhat_stationary and "
                               "the box cases windowed_lr_bhat_*")
            continue
        if spec.get("decision", {}).get("window") or spec.get("decision", {}).get("persistence"):
            skipped[nm] = "window/persistence decision not modelled"
            continue
        tm = spec["timing"]
        N = int(round(tm["hours"] * 3600 * tm["rate_hz"]))
        n0 = int(tm["n0"])
        fk = spec["fault"]["kind"]
        size = spec["fault"]["size"] if fk == "bias" else spec["fault"]["slope"]
        beta_long = s.beta(min(N, 400000))
        sigma = math.sqrt(beta_long[0])
        dec = spec.get("decision", {})
        if "threshold" in dec:
            Hs = [float(dec["threshold"])]
        else:
            Hs = [k * sigma for k in (4.5, 5.0, 5.5, 6.0)]
        mu = s.fault_means(n0, fk, size)
        for H in Hs:
            jobs.append(dict(spec=f"examples/{nm}.toml", name=nm, sys=s, N=N, n0=n0, H=float(H),
                             sigma=sigma, mu=mu, beta=beta_long, kind=fk, size=size))
    return jobs, skipped


# ----------------------------------------------------------------------------- workers


def seed_of(*parts):
    h = 0
    for p in str(parts).encode():
        h = (h * 131 + p) % (2 ** 61 - 1)
    return h


def job_union(c):
    r = union_fa(c["sys"], c["H"], c["N"], seed_of("union", c["name"]), beta=c["beta"],
                 min_samples=(20000 if c["N"] >= 10000 else 50000), max_samples=150000)
    return r


def calibrate_h(beta, mu, target, seed):
    """H (bisection, deterministic) with MD(H) about target, from a quick tilted-GHK estimate
    with common random numbers; only picks the case's threshold, the estimate is made afresh."""
    sigma = math.sqrt(beta[0])
    lo_, hi_ = 0.3 * sigma, (np.max(np.abs(mu)) + 12 * sigma)

    def lmd(H):
        bp = BoxProblem(beta, mu, H)
        rng = np.random.default_rng(seed)
        eta = bp.eta if np.any(bp.xs != 0) else np.zeros(len(mu))
        with np.errstate(all="ignore"):
            w = bp.ghk(rng, 2000, eta)
        m = np.mean(w[np.isfinite(w)])
        return math.log(m) if m > 0 else -1e300

    lt = math.log(target)
    for _ in range(30):
        mid = 0.5 * (lo_ + hi_)
        if lmd(mid) < lt:
            lo_ = mid
        else:
            hi_ = mid
        if hi_ - lo_ < 1e-4 * sigma:
            break
    return float(round(0.5 * (lo_ + hi_) / sigma, 4) * sigma)


def job_box(c):
    if c["H"] is None:
        c["H"] = calibrate_h(c["beta"], c["mu"], c["target"], seed_of("cal", c["name"]))
    r = box_prob(c["beta"], c["mu"], c["H"], seed_of("box", c["name"]))
    r["H"] = c["H"]
    return r


def long_full(c):
    """Whether union_fa will simulate whole paths of more than 20000 frames for this example."""
    b0 = c["beta"][0]
    np1 = c["N"] * 2 * stats.norm.sf(c["H"] / math.sqrt(b0))
    W = significant_lag(c["beta"][: c["N"]])
    return c["N"] > 20000 and not (2 * W + 1 < c["N"] and np1 <= 2e-3)


def job_example_fa(c):
    iid = np.all(c["beta"][1:] == 0.0)
    b0 = c["beta"][0]
    if iid:
        p1 = 2 * stats.norm.sf(c["H"] / math.sqrt(b0))
        v = -math.expm1(c["N"] * math.log1p(-p1))
        return dict(value=v, ci_low=v * (1 - 1e-12), ci_high=v * (1 + 1e-12),
                    method="exact closed form 1 - (1 - p1)^N (independent frames)", secs=0.0)
    return union_fa(c["sys"], c["H"], c["N"], seed_of("exfa", c["spec"], c["H"]), beta=c["beta"],
                    min_samples=300000,
                    max_samples=(8000 if long_full(c) else 300000), target_rel=0.004)


def job_example_md(c):
    beta = c["beta"][: c["n0"]]
    if np.all(c["beta"][1:] == 0.0):
        s = math.sqrt(beta[0])
        H = c["H"]
        pr = special.ndtr((H - c["mu"]) / s) - special.ndtr((-H - c["mu"]) / s)
        v = float(np.prod(pr))
        return dict(value=v, ci_low=v * (1 - 1e-12), ci_high=v * (1 + 1e-12),
                    method="exact closed form prod_i P(|n_i + mu_i| <= H) (independent frames)",
                    secs=0.0)
    return box_prob(beta, c["mu"], c["H"], seed_of("exmd", c["spec"], c["H"], c["n0"]))


def dispatch(arg):
    kind, c = arg
    t = time.time()
    r = {"union": job_union, "box": job_box, "exfa": job_example_fa, "exmd": job_example_md,
         "check": job_check}[kind](c)
    r["wall"] = time.time() - t
    return r


# ----------------------------------------------------------------------------- checks


def exact_n2(beta, H):
    """FA for N = 2 by a 1-D quadrature and by multivariate_normal.cdf inclusion-exclusion."""
    b0, b1 = beta[0], beta[1]
    s = math.sqrt(b0)
    rho = b1 / b0
    sc = s * math.sqrt(1 - rho * rho)
    p1 = 2 * stats.norm.sf(H / s)

    def f(x):  # density of r1 at x times P(|r2| > H | r1 = x)
        m = rho * x
        return stats.norm.pdf(x, scale=s) * (stats.norm.sf((H - m) / sc) + stats.norm.cdf((-H - m) / sc))

    both = 0.0
    for lo_, hi_ in ((H, H + 40 * s), (-H - 40 * s, -H)):
        v, _ = integrate.quad(f, lo_, hi_, epsabs=0, epsrel=1e-12, limit=200)
        both += v
    fa_quad = 2 * p1 - both
    mvn = stats.multivariate_normal(mean=[0, 0], cov=[[b0, b1], [b1, b0]])
    box = (mvn.cdf([H, H]) - mvn.cdf([-H, H]) - mvn.cdf([H, -H]) + mvn.cdf([-H, -H]))
    return fa_quad, 1 - box


def ar1_nystrom_fa(rho, h, N, M=400, K0=3000):
    """Exact N-step false alarm of a standardised AR(1) residual X+ = rho X + sqrt(1-rho^2) e by
    Gauss-Legendre Nystrom iteration of the alarm-free density (first K0 frames), then the
    geometric tail with the settled per-frame hazard (an independent check, not a bracket)."""
    from numpy.polynomial.legendre import leggauss
    s = math.sqrt(1 - rho * rho)
    xg, wg = leggauss(M)
    x, w = xg * h, wg * h
    Kmat = stats.norm.pdf((x[:, None] - rho * x[None, :]) / s) / s * w[None, :]
    esc = stats.norm.sf((h - rho * x) / s) + stats.norm.cdf((-h - rho * x) / s)
    f = stats.norm.pdf(x)
    tot = 2 * stats.norm.sf(h)
    K0 = min(K0, N)
    for _ in range(1, K0):
        tot += np.sum(w * f * esc)
        f = Kmat @ f
    if N > K0:
        a = np.sum(w * f * esc)
        lam = np.sum(w * (Kmat @ f) * esc) / a
        tot += a * (-np.expm1((N - K0) * np.log(lam))) / (1 - lam)
    return float(tot)


def job_check(c):
    out = {}
    if c["what"] == "ar1_nystrom":
        s = c["sys"]
        beta = s.beta(2)
        rho = beta[1] / beta[0]
        h = c["H"] / math.sqrt(beta[0])
        return dict(what=f"AR(1) Nystrom check {c['label']}", exact=ar1_nystrom_fa(rho, h, c["N"]),
                    exact_M800=ar1_nystrom_fa(rho, h, c["N"], M=800))
    if c["what"] == "n2":
        s = c["sys"]
        beta = s.beta(2)
        fq, fm = exact_n2(beta, c["H"])
        r = union_fa(s, c["H"], 2, seed_of("check", c["H"]), beta=beta, target_rel=0.003,
                     min_samples=200000, max_samples=400000)
        out = dict(what="N=2", H=c["H"], quad=fq, mvn=fm, est=r["value"], lo=r["ci_low"],
                   hi=r["ci_high"])
    elif c["what"] == "box_mvn":
        beta, mu, H = c["beta"], c["mu"], c["H"]
        r = box_prob(beta, mu, H, seed_of("checkbox", H))
        mvn = stats.multivariate_normal(mean=np.zeros(len(mu)), cov=linalg.toeplitz(beta),
                                        abseps=1e-10, releps=1e-10, maxpts=10 ** 7)
        ref = mvn.cdf(H - mu, lower_limit=-H - mu)
        out = dict(what="box vs mvn.cdf", ref=float(ref), est=r["value"], lo=r["ci_low"], hi=r["ci_high"])
    return out


# ----------------------------------------------------------------------------- main


def main():
    t_start = time.time()
    ucases = union_cases()
    for c in ucases:
        c["beta"] = c["sys"].beta(c["N"])
    bcases = box_cases()
    ejobs, skipped = example_jobs()
    # example false alarms depend on (spec residual, H, N) only: share between the two guide specs
    fa_keys = {}
    for j in ejobs:
        key = (tuple(np.ravel(j["sys"].A)), tuple(np.ravel(j["sys"].B)), tuple(np.ravel(j["sys"].C)),
               tuple(np.ravel(j["sys"].D)), j["N"], j["H"])
        j["fa_key"] = key
        if key not in fa_keys:
            fa_keys[key] = j
    checks = []
    s_n2 = System([[0.8]], [[1.0]], [[1.0]], [[0.3]])
    sig = math.sqrt(s_n2.beta(1)[0])
    for k in (1.5, 2.5, 3.0):
        checks.append(dict(what="n2", sys=s_n2, H=k * sig))
    bb = System([[0.7]], [[1.0]], [[1.0]], [[0.2]]).beta(5)
    checks.append(dict(what="box_mvn", beta=bb, mu=np.array([0.0, 1.0, 2.0, 2.5, 2.8]), H=2.0 * math.sqrt(bb[0])))

    ex_fa_list = list(fa_keys.values())
    for j in ex_fa_list:
        if j["name"] == "certify_ar1":
            checks.append(dict(what="ar1_nystrom", sys=j["sys"], H=j["H"], N=j["N"], label=j["spec"],
                               key=j["fa_key"]))
    for c in ucases:
        if c["sys"].n == 1 and c["sys"].D[0, 0] == 0.0 and c["sys"].A[0, 0] != 0.0:
            checks.append(dict(what="ar1_nystrom", sys=c["sys"], H=c["H"], N=c["N"], label="union " + c["name"],
                               key=c["name"]))
    tasks = []
    # heavy ones first
    tasks += [("exfa", j) for j in ex_fa_list]
    tasks += [("union", c) for c in ucases]
    tasks += [("box", c) for c in bcases]
    tasks += [("exmd", j) for j in ejobs]
    tasks += [("check", c) for c in checks]
    nproc = int(os.environ.get("BRACKETS_PROCS", "2"))
    with Pool(nproc) as pool:
        results = pool.map(dispatch, tasks, chunksize=1)
    it = iter(results)
    exfa_res = {}
    for j in ex_fa_list:
        exfa_res[j["fa_key"]] = next(it)
    ures = [next(it) for _ in ucases]
    bres = [next(it) for _ in bcases]
    for c, r in zip(bcases, bres):
        c["H"] = r["H"]
    exmd_res = [next(it) for _ in ejobs]
    cres = [next(it) for _ in checks]

    def rel(r):
        return (r["ci_high"] - r["ci_low"]) / 2 / r["value"]

    union = []
    worst = (0.0, "")
    for c, r in zip(ucases, ures):
        e = dict(name=c["name"], beta=[float(x) for x in c["beta"]], threshold=c["H"], frames=c["N"],
                 value=r["value"], ci_low=r["ci_low"], ci_high=r["ci_high"], method=r["method"])
        notes = []
        if np.all(c["beta"][1:] == 0.0):
            b0 = c["beta"][0]
            p1 = 2 * stats.norm.sf(c["H"] / math.sqrt(b0))
            ex = -math.expm1(c["N"] * math.log1p(-p1))
            cov = r["ci_low"] <= ex <= r["ci_high"]
            notes.append(f"independent frames: exact 1-(1-p1)^N = {ex!r}; inside the CI: {cov}")
            print(f"CHECK union iid {c['name']}: exact {ex:.6e} est {r['value']:.6e} "
                  f"[{r['ci_low']:.6e}, {r['ci_high']:.6e}] covered={cov}")
        if c["name"].startswith("windowed_lr"):
            notes.append("the b-hat (mean of the last 5 residuals) of examples/windowed_lr.toml's parallel-model "
                         "residual e+ = 0.9 e + 0.2 v, r = e + 0.3 v (u cancels), stationary start, "
                         "threshold eps = 1.2, N = horizon 200 (the spec itself starts from x0 = 0; this case "
                         "does not)")
        if rel(r) > 0.05:
            notes.append(f"relative CI half-width {rel(r):.3f} exceeds 5 %")
        if notes:
            e["note"] = "; ".join(notes)
        union.append(e)
        if rel(r) > worst[0]:
            worst = (rel(r), "union " + c["name"])
        print(f"union {c['name']:32s} N={c['N']:6d} FA={r['value']:.4e} rel={rel(r):.4f} "
              f"W={r.get('W')} Np1={r.get('Np1'):.3e} t={r['wall']:.1f}s")
    box = []
    for c, r in zip(bcases, bres):
        e = dict(name=c["name"], beta=[float(x) for x in c["beta"]], means=[float(x) for x in c["mu"]],
                 threshold=c["H"], value=r["value"], ci_low=r["ci_low"], ci_high=r["ci_high"],
                 method=r["method"] + "; means: " + c["how"])
        notes = []
        if np.all(c["beta"][1:] == 0.0):
            s = math.sqrt(c["beta"][0])
            ex = float(np.prod(special.ndtr((c["H"] - c["mu"]) / s) - special.ndtr((-c["H"] - c["mu"]) / s)))
            cov = r["ci_low"] <= ex <= r["ci_high"]
            notes.append(f"independent frames: exact prod = {ex!r}; inside the CI: {cov}")
            print(f"CHECK box iid {c['name']}: exact {ex:.6e} est {r['value']:.6e} "
                  f"[{r['ci_low']:.6e}, {r['ci_high']:.6e}] covered={cov}")
        if rel(r) > 0.05:
            notes.append(f"relative CI half-width {rel(r):.3f} exceeds 5 %")
        if notes:
            e["note"] = "; ".join(notes)
        box.append(e)
        if rel(r) > worst[0]:
            worst = (rel(r), "box " + c["name"])
        print(f"box   {c['name']:32s} N0={len(c['mu']):3d} MD={r['value']:.4e} rel={rel(r):.4f} "
              f"t={r['wall']:.1f}s {r['method'][:40]}")
    examples = []
    for j, rmd in zip(ejobs, exmd_res):
        rfa = exfa_res[j["fa_key"]]
        e = dict(spec=j["spec"], sigma=j["sigma"], threshold=j["H"], frames=j["N"], n0=j["n0"],
                 false_alarm=dict(value=rfa["value"], ci_low=rfa["ci_low"], ci_high=rfa["ci_high"]),
                 missed_detection=dict(value=rmd["value"], ci_low=rmd["ci_low"], ci_high=rmd["ci_high"]),
                 beta_head=[float(x) for x in j["beta"][:3]],
                 method=f"false alarm: {rfa['method']}; missed detection (M(1), the box of the N0 faulty "
                        f"frames, fault {j['kind']} {j['size']!r}): {rmd['method']}")
        examples.append(e)
        for nm, r in (("FA", rfa), ("MD", rmd)):
            if rel(r) > worst[0]:
                worst = (rel(r), f"example {j['spec']} H={j['H']:.6g} {nm}")
        print(f"example {j['spec']:38s} H={j['H']:.6g} FA={rfa['value']:.4e} rel={rel(rfa):.4f} "
              f"MD={rmd['value']:.4e} rel={rel(rmd):.4f}")
    for c, r in zip(checks, cres):
        if c["what"] == "ar1_nystrom":
            est = exfa_res[c["key"]] if c["key"] in exfa_res else ures[[u["name"] for u in ucases].index(c["key"])]
            r["est"], r["lo"], r["hi"] = est["value"], est["ci_low"], est["ci_high"]
            r["covered"] = est["ci_low"] <= r["exact"] <= est["ci_high"]
        elif "lo" in r:
            refs = [r[k] for k in ("quad", "mvn", "ref") if k in r]
            r["covered"] = all(r["lo"] <= v <= r["hi"] for v in refs)
        print("CHECK", r)
    desc = (
        "Reference values computed independently of fdcert (numpy/scipy only) for testing its lower and "
        "upper bounds. union: N-step false alarm P(max_{1<=i<=N} |r_i| > H) of a stationary Gaussian "
        "sequence with autocovariances beta (beta[d] = E[r_0 r_d], d = 0..N-1), by the union "
        "importance-sampling estimator N p1 / C over exact stationary paths of the state-space system "
        "the betas come from. box: P(|n_i + mu_i| <= H, i = 0..N0-1), n ~ N(0, toeplitz(beta)), by "
        "GHK (untilted or tilted to the dominating point) or mean-shift importance sampling, the one with "
        "the smallest pilot cv. examples: both for examples/*.toml certify specs (N = round(hours*3600*"
        "rate_hz), N0 = timing.n0, H = decision.threshold or k*sigma, k = 4.5, 5, 5.5, 6 for optimize = true; "
        "bias f_i = size, ramp f_i = slope*(i+1); means from the zero state; the false alarm is that of the "
        "stationary residual, the missed detection is M(1), the box of the N0 faulty frames). "
        "Every [ci_low, ci_high] is a 95 % confidence interval (CLT, or Clopper-Pearson where few "
        "samples show more than one exceedance), widened by the local-window bias allowance (N p1)^2 "
        "where only frames J-W..J+W are simulated. Skipped examples: "
        + "; ".join(f"{k}: {v}" for k, v in skipped.items())
        + ". The two guide specs share one false-alarm computation (same residual, N and H). "
        "Seeds are fixed; see the generator's docstring.")
    doc = dict(generator="testdata/gen/brackets.py", description=desc, union=union, box=box, examples=examples)
    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {OUT}: {len(union)} union, {len(box)} box, {len(examples)} examples; "
          f"largest relative CI half-width {worst[0]:.4f} ({worst[1]}); "
          f"{time.time() - t_start:.0f} s")


if __name__ == "__main__":
    main()
