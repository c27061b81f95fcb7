//! A rigorous upper bound on the missed detection of a threshold test on a
//! stationary Gaussian residual of any order, after a fault that adds known
//! means in the N0 frames from the failure on.
//!
//! # Derivation (docs/certify.md, "missed detection")
//! M(k) = P(no alarm in frames 1 … k+N0-1 | T_1 = k).  Dropping the frames
//! before k only enlarges the event, and by stationarity the rest does not
//! depend on k: `M(k) <= M(1) = P(n ∈ C)`, where n = (n_0 … n_{N0-1}) is the
//! noise in the faulty frames, n ~ N(0, Σ) with Σ_ij = β_|i-j|, and
//! `C = {x : |x_i + μ_i| <= H for all i}` is a box.  Two bounds follow:
//! - **one frame**: P(n ∈ C) <= min_i P(|n_i + μ_i| <= H);
//! - **a half-space**: for any direction v, C lies in the half-space
//!   {x : vᵀx >= c(v)}, `c(v) = min_{x∈C} vᵀx = Σ_i min(v_i l_i, v_i u_i)`
//!   (exact for a box), and vᵀn ~ N(0, vᵀΣv), so
//!   `P(n ∈ C) <= Φ̄(c(v) / √(vᵀΣv))` whenever c(v) > 0.
//!   The bound holds for every v; the best is v = Σ⁻¹x* with x* the point of C
//!   nearest the origin in the metric Σ⁻¹ (the dominating point of the rare
//!   event), found here by a primal active-set method.  How well x* is found changes
//!   only how tight the bound is, never whether it holds.
//!
//! Rounding: c(v) is lowered and vᵀΣv raised by 4·N0·ε relative to the sizes
//! summed, so the reported bound is a bound on the computed Σ and μ.

use crate::error::{CertifyError, require};
use fdcert_gauss::{norm_sf, prob_inside};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::faer::linalg::solvers::Solve;
use serde::Serialize;

/// The missed-detection bound and its pieces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissBound {
    /// min(single_frame, halfspace): an upper bound on M(k) for every k.
    pub value: f64,
    /// min over the faulty frames of P(|r| <= H).
    pub single_frame: f64,
    /// Φ̄(c(v)/√(vᵀΣv)) at the dominating point's direction (1 when the box holds the origin).
    pub halfspace: f64,
    /// The dominating point x* of the noise in the faulty frames (the
    /// importance-sampling shift of the validation).
    pub dominating_point: Vec<f64>,
}

/// Lower-triangular Cholesky factor of a symmetric matrix; `None` unless it
/// is numerically positive definite (every pivot above 1e-13 of the largest diagonal).
pub(crate) fn cholesky(a: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale = (0..n).map(|i| a[i][i]).fold(0.0f64, f64::max);
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 1e-13 * scale {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// The Toeplitz matrix Σ_ij = β_|i-j|, i, j < n.
pub(crate) fn toeplitz(beta: &[f64], n: usize) -> Vec<Vec<f64>> {
    (0..n).map(|i| (0..n).map(|j| beta[i.abs_diff(j)]).collect()).collect()
}

/// Solves L Lᵀ y = x.
pub(crate) fn cholesky_solve(l: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut z = vec![0.0; n];
    for i in 0..n {
        z[i] = (x[i] - (0..i).map(|k| l[i][k] * z[k]).sum::<f64>()) / l[i][i];
    }
    let mut y = vec![0.0; n];
    for i in (0..n).rev() {
        y[i] = (z[i] - (i + 1..n).map(|k| l[k][i] * y[k]).sum::<f64>()) / l[i][i];
    }
    y
}

/// Most active-set iterations for the dominating point (each fixes or frees coordinates).
const ACTIVE_SET_ITERATIONS: usize = 200;

/// The dominating point: argmin xᵀΣ⁻¹x over the box [lo, hi] (a strictly
/// convex quadratic on a box), by the primal active-set method: with the
/// coordinates at a bound fixed, the free ones solve Q_FF x_F = -Q_FA x_A
/// (Q = Σ⁻¹); a step that would leave the box stops at the first bound and
/// fixes it; a fixed coordinate whose gradient points into the box is freed.
/// Every step lowers the objective, so the method ends (at the minimiser) in
/// finitely many iterations; the iteration cap only guards against rounding.
fn dominating_point(l: &[Vec<f64>], lo: &[f64], hi: &[f64]) -> Vec<f64> {
    let n = lo.len();
    let q: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            cholesky_solve(l, &e)
        })
        .collect();
    let grad = |x: &[f64]| -> Vec<f64> { (0..n).map(|i| (0..n).map(|j| q[i][j] * x[j]).sum()).collect() };
    let mut x: Vec<f64> = (0..n).map(|i| 0.0f64.clamp(lo[i], hi[i])).collect();
    // Coordinates not containing 0 in their range start at their bound nearest 0.
    let mut fixed: Vec<bool> = (0..n).map(|i| x[i] != 0.0).collect();
    for _ in 0..ACTIVE_SET_ITERATIONS {
        let free: Vec<usize> = (0..n).filter(|&i| !fixed[i]).collect();
        // The minimiser with the fixed coordinates held.
        let target: Vec<f64> = if free.is_empty() {
            x.clone()
        } else {
            let sub: Vec<Vec<f64>> = free.iter().map(|&i| free.iter().map(|&j| q[i][j]).collect()).collect();
            let rhs: Vec<f64> =
                free.iter().map(|&i| -(0..n).filter(|&j| fixed[j]).map(|j| q[i][j] * x[j]).sum::<f64>()).collect();
            let Some(lf) = cholesky(&sub) else { break };
            let y = cholesky_solve(&lf, &rhs);
            let mut t = x.clone();
            for (k, &i) in free.iter().enumerate() {
                t[i] = y[k];
            }
            t
        };
        // Step toward it, stopping at the first bound crossed.
        let mut step = 1.0f64;
        let mut blocking = None;
        for &i in &free {
            let d = target[i] - x[i];
            let room = if d > 0.0 {
                hi[i] - x[i]
            } else if d < 0.0 {
                lo[i] - x[i]
            } else {
                continue;
            };
            let s = (room / d).max(0.0);
            if s < step {
                step = s;
                blocking = Some(i);
            }
        }
        for &i in &free {
            x[i] = (x[i] + step * (target[i] - x[i])).clamp(lo[i], hi[i]);
        }
        if let Some(i) = blocking {
            x[i] = if target[i] > x[i] { hi[i] } else { lo[i] };
            fixed[i] = true;
            continue;
        }
        // At the subproblem's minimiser: free the fixed coordinate whose gradient points most into the box.
        let g = grad(&x);
        let release = (0..n)
            .filter(|&i| fixed[i] && ((x[i] == lo[i] && g[i] < 0.0) || (x[i] == hi[i] && g[i] > 0.0)))
            .max_by(|&a, &b| g[a].abs().total_cmp(&g[b].abs()));
        match release {
            Some(i) => fixed[i] = false,
            None => break,
        }
    }
    x
}

/// The bound of the module doc on M(k), every k, for a threshold test
/// `|r| > threshold` whose stationary noise has autocovariances `beta`
/// (β_0 … β_{N0-1} at least) and whose fault adds `means` (N0 frames).
///
/// # Errors
/// A threshold that is not positive, no faulty frame, fewer covariances than
/// frames, a non-positive β_0, non-finite means.
///
/// # Accuracy
/// A bound on every input (property test against exact AR(1) values and the
/// closed form for independent frames, tests/bounds.rs); the halfspace part
/// is tight to a factor that grows like the square root of the distance
/// c/σ_v (it is the Gaussian tail of the nearest face of C).
///
/// [ref: beyond]
pub fn halfspace_miss_bound(beta: &[f64], means: &[f64], threshold: f64) -> Result<MissBound, CertifyError> {
    Ok(FaultBox::new(beta, means, threshold)?.halfspace())
}

/// The box C of the module doc for checked inputs, with Σ and its Cholesky
/// factor: built once per residual and threshold, it serves the half-space,
/// minimax and tilted bounds alike.
pub(crate) struct FaultBox<'a> {
    beta: &'a [f64],
    means: &'a [f64],
    threshold: f64,
    lo: Vec<f64>,
    hi: Vec<f64>,
    sigma: Vec<Vec<f64>>,
    /// `None` where Σ is not numerically positive definite.
    factor: Option<Vec<Vec<f64>>>,
}

impl<'a> FaultBox<'a> {
    /// # Errors
    /// Those of [`halfspace_miss_bound`].
    pub(crate) fn new(beta: &'a [f64], means: &'a [f64], threshold: f64) -> Result<Self, CertifyError> {
        let n0 = means.len();
        require(threshold > 0.0 && threshold.is_finite(), "threshold", threshold, "positive and finite")?;
        require(n0 >= 1, "n0", 0.0, "at least one faulty frame")?;
        require(beta.len() >= n0, "autocovariance lags", beta.len() as f64, "at least N0")?;
        require(beta[0] > 0.0 && beta[0].is_finite(), "beta0", beta[0], "a positive, finite variance")?;
        if let Some(&bad) = means.iter().find(|m| !m.is_finite()) {
            return Err(CertifyError::InvalidParameter { name: "fault mean", value: bad, expected: "finite" });
        }
        let lo = means.iter().map(|m| -threshold - m).collect();
        let hi = means.iter().map(|m| threshold - m).collect();
        let sigma = toeplitz(beta, n0);
        let factor = cholesky(&sigma);
        Ok(FaultBox { beta, means, threshold, lo, hi, sigma, factor })
    }

    /// The threshold H of the test.
    pub(crate) fn threshold(&self) -> f64 {
        self.threshold
    }

    /// [`halfspace_miss_bound`] of the box.
    pub(crate) fn halfspace(&self) -> MissBound {
        let (beta, means, threshold, lo, hi) = (self.beta, self.means, self.threshold, &self.lo, &self.hi);
        let n0 = means.len();
        let sd = beta[0].sqrt();
        let single_frame = means.iter().map(|&m| prob_inside(threshold, m, sd)).fold(1.0, f64::min);
        let contains_origin = lo.iter().zip(hi).all(|(a, b)| *a <= 0.0 && 0.0 <= *b);
        let (halfspace, x_star) = match &self.factor {
            Some(l) if !contains_origin => {
                let x = dominating_point(l, lo, hi);
                let v = cholesky_solve(l, &x);
                let eps = 4.0 * n0 as f64 * f64::EPSILON;
                let c: f64 = (0..n0).map(|i| (v[i] * lo[i]).min(v[i] * hi[i])).sum();
                let c_size: f64 = (0..n0).map(|i| v[i].abs() * lo[i].abs().max(hi[i].abs())).sum();
                let var: f64 = (0..n0).map(|i| (0..n0).map(|j| v[i] * beta[i.abs_diff(j)] * v[j]).sum::<f64>()).sum();
                let var_size: f64 =
                    (0..n0).map(|i| (0..n0).map(|j| (v[i] * beta[i.abs_diff(j)] * v[j]).abs()).sum::<f64>()).sum();
                let c_low = c - eps * c_size;
                let sd_high = (var + eps * var_size).sqrt() * (1.0 + f64::EPSILON);
                (if c_low > 0.0 && sd_high > 0.0 { norm_sf(c_low / sd_high) } else { 1.0 }, x)
            }
            _ => (1.0, (0..n0).map(|i| 0.0f64.clamp(lo[i], hi[i])).collect()),
        };
        MissBound { value: single_frame.min(halfspace), single_frame, halfspace, dominating_point: x_star }
    }

    /// [`minimax_miss_bound`] of the box.
    pub(crate) fn minimax(&self) -> Option<f64> {
        let (lo, hi, sigma) = (&self.lo, &self.hi, &self.sigma);
        let natural: Vec<usize> = (0..lo.len()).collect();
        let reversed: Vec<usize> = (0..lo.len()).rev().collect();
        let mut best: Option<f64> = None;
        for order in [natural, reversed, greedy_order(sigma, lo, hi)] {
            let permuted: Vec<Vec<f64>> = order.iter().map(|&i| order.iter().map(|&j| sigma[i][j]).collect()).collect();
            let (lo_p, hi_p): (Vec<f64>, Vec<f64>) = order.iter().map(|&i| (lo[i], hi[i])).unzip();
            if let Some(b) = cholesky(&permuted).and_then(|l| minimax_tilting_bound(&l, &lo_p, &hi_p)) {
                best = Some(best.map_or(b, |a| a.min(b)));
            }
        }
        best
    }

    /// [`tilted_miss_lower_bound`] of the box, `upper` its [`FaultBox::halfspace`].
    pub(crate) fn tilted_lower(&self, upper: &MissBound) -> MissLowerBound {
        let (beta, means, threshold, lo, hi) = (self.beta, self.means, self.threshold, &self.lo, &self.hi);
        let n0 = means.len();
        let x_star = &upper.dominating_point;
        let centre: Vec<f64> = means.iter().map(|m| -m).collect();
        let mut best = (tilted_ln_bound(beta, &vec![0.0; n0], lo, hi), vec![0.0; n0]);
        if let Some(l) = &self.factor {
            let sd = beta[0].sqrt();
            let ratio =
                |k: usize, low: f64, high: f64| low * (high / low).powf(k as f64 / (TILT_CANDIDATES - 1) as f64);
            let toward_centre = (0..TILT_CANDIDATES).map(|k| {
                let s = ratio(k, 1e-6, 1.0);
                (0..n0).map(|i| x_star[i] + s * (centre[i] - x_star[i])).collect::<Vec<f64>>()
            });
            let pushed_in = (0..TILT_CANDIDATES).map(|k| {
                let push = ratio(k, 1e-4 * sd, threshold);
                (0..n0).map(|i| x_star[i].max(lo[i] + push).min(hi[i] - push)).collect::<Vec<f64>>()
            });
            for t in toward_centre.chain(pushed_in) {
                let a = cholesky_solve(l, &t);
                let ln = tilted_ln_bound(beta, &a, lo, hi);
                if ln > best.0 {
                    best = (ln, a);
                }
            }
        }
        let value = if best.0 == f64::NEG_INFINITY { 0.0 } else { best.0.exp() * (1.0 - 1e-12) };
        MissLowerBound { value: value.min(upper.value), tilt: best.1 }
    }
}

/// Newton iterations (each with a backtracking line search) for the minimax saddle point.
const MINIMAX_ITERATIONS: usize = 60;

/// The standard normal truncated to [a, b]: its mass Z = Φ(b) − Φ(a), ln Z,
/// mean w and variance s; `None` where the mass underflows.
fn truncated(a: f64, b: f64) -> Option<(f64, f64, f64)> {
    let mass = prob_inside(0.5 * (b - a), -0.5 * (a + b), 1.0);
    if mass.is_nan() || mass <= 0.0 {
        return None;
    }
    let ln_mass = mass.ln();
    let ln_sqrt_2pi = 0.5 * std::f64::consts::TAU.ln();
    let ratio = |x: f64| (-0.5 * x * x - ln_sqrt_2pi - ln_mass).exp();
    let (ra, rb) = (ratio(a), ratio(b));
    let w = ra - rb;
    // x φ(x)/Z is 0 at an infinite end.
    let moment = |x: f64, r: f64| if r == 0.0 { 0.0 } else { x * r };
    let s = (1.0 + moment(a, ra) - moment(b, rb) - w * w).clamp(1e-300, 1.0);
    Some((ln_mass, w, s))
}

/// The μ whose N(μ, 1) truncated to [lo, hi] has mean `target` (the mean
/// rises with μ at the rate of the truncated variance, from lo to hi):
/// Newton steps kept inside a bisection bracket.  `None` unless lo < target < hi.
fn tilt_for_mean(lo: f64, hi: f64, target: f64) -> Option<f64> {
    if !(lo < target && target < hi) {
        return None;
    }
    let mean = |mu: f64| truncated(lo - mu, hi - mu).map(|(_, w, s)| (mu + w, s));
    let (mut below, mut above) = (f64::NEG_INFINITY, f64::INFINITY);
    let mut mu = target;
    for _ in 0..200 {
        let (m, s) = mean(mu)?;
        let miss = m - target;
        if miss.abs() <= 1e-15 * (1.0 + target.abs()) {
            return Some(mu);
        }
        if miss > 0.0 {
            above = mu
        } else {
            below = mu
        }
        let newton = mu - miss / s;
        mu = if newton > below && newton < above {
            newton
        } else if below.is_finite() && above.is_finite() {
            0.5 * (below + above)
        } else if below.is_finite() {
            below + (1.0 + (below - target).abs())
        } else {
            above - (1.0 + (above - target).abs())
        };
    }
    Some(mu)
}

/// The whitened box of the minimax tilting: L̃ = L/diag(L) below the
/// diagonal and the bounds scaled by diag(L).
struct Whitened {
    lt: Vec<Vec<f64>>,
    ls: Vec<f64>,
    us: Vec<f64>,
}

/// ψ(z; μ*(z)) of Botev's tilting with each μ_k (k < d−1) at the minimum of its
/// convex term and μ_(d−1) = 0, with the pieces the gradient and Hessian need.
struct Saddle {
    mu: Vec<f64>,
    psi: f64,
    /// Σ |terms of ψ|, the size its rounding is relative to.
    psi_size: f64,
    w: Vec<f64>,
    s: Vec<f64>,
}

impl Whitened {
    fn saddle(&self, z: &[f64]) -> Option<Saddle> {
        let d = self.ls.len();
        let (mut mu, mut w, mut s) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let (mut psi, mut psi_size) = (0.0, 0.0);
        for k in 0..d {
            let shift: f64 = (0..k).map(|j| self.lt[k][j] * z[j]).sum();
            let (lo, hi) = (self.ls[k] - shift, self.us[k] - shift);
            if k + 1 < d {
                mu[k] = tilt_for_mean(lo, hi, z[k])?;
            }
            let (ln_mass, wk, sk) = truncated(lo - mu[k], hi - mu[k])?;
            (w[k], s[k]) = (wk, sk);
            let terms = [0.5 * mu[k] * mu[k], -z[k] * mu[k], ln_mass];
            psi += terms.iter().sum::<f64>();
            psi_size += terms.iter().map(|t| t.abs()).sum::<f64>();
        }
        Some(Saddle { mu, psi, psi_size, w, s })
    }

    /// ∇_z ψ at (z, μ) in all d coordinates: −μ_j + Σ_{k>j} L̃_kj w_k.
    fn gradient(&self, p: &Saddle) -> Vec<f64> {
        let d = self.ls.len();
        (0..d).map(|j| -p.mu[j] + (j + 1..d).map(|k| self.lt[k][j] * p.w[k]).sum::<f64>()).collect()
    }

    /// The Hessian of z ↦ ψ(z; μ*(z)) in z_0 … z_(d−2): ψ_zz − ψ_zμ ψ_μμ⁻¹ ψ_μz,
    /// with ∂w_k/∂z_i = −L̃_ki (1 − s_k), ∂w_k/∂μ_k = −(1 − s_k), ψ_μμ = diag(s).
    fn hessian(&self, p: &Saddle) -> Vec<Vec<f64>> {
        let m = self.ls.len() - 1;
        let lt = &self.lt;
        let zz = |j: usize, i: usize| -(j.max(i) + 1..=m).map(|k| lt[k][j] * (1.0 - p.s[k]) * lt[k][i]).sum::<f64>();
        let zmu = |j: usize, i: usize| {
            if i == j {
                -1.0
            } else if i > j {
                -lt[i][j] * (1.0 - p.s[i])
            } else {
                0.0
            }
        };
        (0..m)
            .map(|j| (0..m).map(|i| zz(j, i) - (0..m).map(|q| zmu(j, q) * zmu(i, q) / p.s[q]).sum::<f64>()).collect())
            .collect()
    }
}

/// Botev's minimax-tilting upper bound on P(n ∈ C), n ~ N(0, LLᵀ), C = [lo, hi].
///
/// # Derivation (docs/certify.md, "missed detection: the minimax bound")
/// With n = Lz, z ~ N(0, I), Botev (2017) samples z_k from N(μ_k, 1)
/// truncated to the interval that keeps frame k in the box given z_1 …
/// z_(k-1), so that P(C) = E_g[exp ψ(Z; μ)] with ψ(z; μ) = Σ_k (μ_k²/2 −
/// z_k μ_k + ln Z_k(z, μ_k)) and μ_d = 0.  For every μ, P(C) <= sup_{z∈P} exp
/// ψ(z; μ) over the sampler's support P = {z : Lz ∈ C}; ψ is concave in z
/// (ln(Φ(b) − Φ(a)) is jointly concave, its arguments affine in z), so for any
/// ẑ, `sup_P ψ <= ψ(ẑ) + max_{y∈C} (L⁻ᵀg)ᵀy − gᵀẑ`, g = ∇_z ψ(ẑ; μ).  ψ is
/// convex in μ (ψ_μμ = diag of the truncated variances), so its saddle point
/// maximises the concave z ↦ min_μ ψ(z; μ), found by damped Newton steps from
/// the box's centre; there g = 0 and the bound is Botev's minimax value.
/// Where the iteration stops short it still holds, only looser.  Every term
/// is raised by 1e-10 of its size for rounding.  `None` where a truncated
/// mass underflows.
fn minimax_tilting_bound(l: &[Vec<f64>], lo: &[f64], hi: &[f64]) -> Option<f64> {
    let d = lo.len();
    let box_ = Whitened {
        lt: (0..d).map(|k| (0..k).map(|j| l[k][j] / l[k][k]).collect()).collect(),
        ls: (0..d).map(|k| lo[k] / l[k][k]).collect(),
        us: (0..d).map(|k| hi[k] / l[k][k]).collect(),
    };
    // Start at the box's centre, z = L⁻¹ (lo + hi)/2, strictly inside P.
    let mut z = vec![0.0; d];
    for k in 0..d {
        z[k] = (0.5 * (lo[k] + hi[k]) - (0..k).map(|j| l[k][j] * z[j]).sum::<f64>()) / l[k][k];
    }
    let mut p = box_.saddle(&z)?;
    let m = d - 1;
    for _ in 0..MINIMAX_ITERATIONS {
        let g = box_.gradient(&p);
        if m == 0 || g[..m].iter().all(|x| x.abs() <= 1e-13) {
            break;
        }
        let neg_h: Vec<Vec<f64>> =
            box_.hessian(&p).into_iter().map(|row| row.into_iter().map(|x| -x).collect()).collect();
        let Some(step) = solve_dense(&neg_h, &g[..m]) else { break };
        let mut scale = 1.0;
        let mut moved = false;
        for _ in 0..40 {
            let trial: Vec<f64> = (0..d).map(|i| if i < m { z[i] + scale * step[i] } else { z[i] }).collect();
            if let Some(q) = box_.saddle(&trial)
                && q.psi > p.psi
            {
                (z, p, moved) = (trial, q, true);
                break;
            }
            scale *= 0.5;
        }
        if !moved {
            break;
        }
    }
    let g = box_.gradient(&p);
    let mut c = vec![0.0; d];
    for i in (0..d).rev() {
        c[i] = (g[i] - (i + 1..d).map(|k| l[k][i] * c[k]).sum::<f64>()) / l[i][i];
    }
    let linear: f64 =
        (0..d).map(|i| (c[i] * lo[i]).max(c[i] * hi[i])).sum::<f64>() - (0..d).map(|j| g[j] * z[j]).sum::<f64>();
    let linear_size: f64 = (0..d).map(|i| c[i].abs() * lo[i].abs().max(hi[i].abs()) + (g[i] * z[i]).abs()).sum();
    let exponent = p.psi + linear + 1e-10 * (p.psi_size + linear_size);
    exponent.is_finite().then(|| (exponent.exp() * (1.0 + 1e-12)).min(1.0))
}

/// Solves `a x = b` by LU with partial pivoting; `None` if the solution is not finite.
fn solve_dense(a: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let m = Mat::from_fn(n, n, |i, j| a[i][j]);
    let x = m.partial_piv_lu().solve(Mat::from_fn(n, 1, |i, _| b[i]));
    let x: Vec<f64> = (0..n).map(|i| x[(i, 0)]).collect();
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// The Genz–Bretz order of the frames for the tilting: at each step the frame
/// whose conditional interval, given the truncated means of those before, is
/// least probable (Botev's `cholperm`).  Any order gives a bound; this one
/// usually gives the tightest.
fn greedy_order(sigma: &[Vec<f64>], lo: &[f64], hi: &[f64]) -> Vec<usize> {
    let d = lo.len();
    let mut order: Vec<usize> = (0..d).collect();
    // Rows of the partial Cholesky factor, in the current order's positions.
    let mut l = vec![vec![0.0; d]; d];
    let mut y = vec![0.0; d];
    for k in 0..d {
        let mut pick = (k, f64::INFINITY, 0.0, 0.0, 0.0);
        for i in k..d {
            let oi = order[i];
            let var = sigma[oi][oi] - (0..k).map(|j| l[i][j] * l[i][j]).sum::<f64>();
            if var.is_nan() || var <= 0.0 {
                continue;
            }
            let sd = var.sqrt();
            let shift: f64 = (0..k).map(|j| l[i][j] * y[j]).sum();
            let (a, b) = ((lo[oi] - shift) / sd, (hi[oi] - shift) / sd);
            let mass = prob_inside(0.5 * (b - a), -0.5 * (a + b), 1.0);
            if mass < pick.1 {
                pick = (i, mass, sd, a, b);
            }
        }
        let (i, _, sd, a, b) = pick;
        if sd == 0.0 {
            break;
        }
        order.swap(k, i);
        l.swap(k, i);
        l[k][k] = sd;
        let ok = order[k];
        for r in k + 1..d {
            let or = order[r];
            l[r][k] = (sigma[or][ok] - (0..k).map(|j| l[r][j] * l[k][j]).sum::<f64>()) / sd;
        }
        y[k] = truncated(a, b).map_or(0.5 * (a + b), |(_, w, _)| w);
    }
    order
}

/// Botev's minimax-tilting upper bound on M(k), every k, for the threshold
/// test of [`halfspace_miss_bound`]: the minimax value of the exponential
/// tilting that makes the validation's sampler efficient is also a
/// deterministic bound on the box probability (see the derivation at the
/// private `minimax_tilting_bound`: the linearisation of the concave ψ makes it a bound at any
/// point the Newton iteration stops).  Tighter than the half-space bound
/// wherever several faulty frames matter (measured in tests/brackets.rs);
/// `None` where Σ is not numerically positive definite or a truncated mass
/// underflows (beyond some 37 standard deviations).
///
/// # Errors
/// Those of [`halfspace_miss_bound`].
///
/// # Examples
/// ```
/// // Three independent frames: the bound is the product itself (to rounding).
/// let b = fdcert_certify::minimax_miss_bound(&[1.0, 0.0, 0.0], &[6.0, 7.0, 8.0], 2.0).unwrap().unwrap();
/// let truth: f64 = [6.0, 7.0, 8.0].iter().map(|&m| fdcert_gauss::prob_inside(2.0, m, 1.0)).product();
/// assert!(b >= truth && b < truth * (1.0 + 1e-8));
/// ```
///
/// [ref: beyond]
pub fn minimax_miss_bound(beta: &[f64], means: &[f64], threshold: f64) -> Result<Option<f64>, CertifyError> {
    Ok(FaultBox::new(beta, means, threshold)?.minimax())
}

/// The lower bound of the module doc ("the other side") on M(1), with the
/// tilt that gave it, from which every M(k) is bounded below too.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MissLowerBound {
    /// A lower bound on M(1) = P(n ∈ C).
    pub value: f64,
    /// a of the tilt: the shifted law is N(Σa, Σ), so its quadratic cost is aᵀΣa.
    pub tilt: Vec<f64>,
}

/// Candidate tilts per family of the lower bound's search.
const TILT_CANDIDATES: usize = 48;

/// ln of the lower bound `exp(-aᵀΣa/2) Π_i P(|y_i| <= h_i)` for the tilt
/// `a`, y ~ N(0, Σ), where h_i is the half-width of the largest interval
/// about (Σa)_i inside [lo_i, hi_i]; every rounding moves it down
/// (γ = 2(n0 + 2)ε bounds the relative error of each product sum).
fn tilted_ln_bound(beta: &[f64], a: &[f64], lo: &[f64], hi: &[f64]) -> f64 {
    let n0 = a.len();
    let sd = beta[0].sqrt();
    let gamma = 2.0 * (n0 as f64 + 2.0) * f64::EPSILON;
    let mut q = 0.0;
    let mut q_error = 0.0;
    let mut ln_box = 0.0;
    for i in 0..n0 {
        let (mut t, mut size) = (0.0, 0.0);
        for (j, aj) in a.iter().enumerate() {
            let term = beta[i.abs_diff(j)] * aj;
            t += term;
            size += term.abs();
        }
        let err = gamma * size;
        let h = (t - lo[i]).min(hi[i] - t) - err - f64::EPSILON * (lo[i].abs() + hi[i].abs() + t.abs());
        if h.is_nan() || h <= 0.0 {
            return f64::NEG_INFINITY;
        }
        q += a[i] * t;
        q_error += a[i].abs() * err + gamma * (a[i] * t).abs();
        ln_box += (prob_inside(h, 0.0, sd) * (1.0 - 1e-13)).ln();
    }
    -0.5 * (q + q_error) + ln_box
}

/// A rigorous lower bound on M(k) for every k of a threshold test on a
/// stationary Gaussian residual (autocovariances `beta`, at least N0 lags)
/// whose fault adds `means` in the N0 faulty frames.
///
/// # Derivation (docs/certify.md, "missed detection: the lower bound")
/// For any tilt a, let t = Σa and C_t the largest box symmetric about t
/// inside C (half-widths h_i).  Under Q = N(t, Σ) the likelihood ratio is
/// w(n) = exp(-aᵀn + aᵀΣa/2), and C_t is symmetric about Q's mean, so
/// E_Q[n | C_t] = t and by Jensen
/// `P(C) >= P(C_t) = Q(C_t) E_Q[w | C_t] >= Q(C_t) exp(-aᵀΣa/2)`;
/// Šidák's inequality gives `Q(C_t) >= Π_i P(|y_i| <= h_i)`.  The tilt is
/// searched on the segment from the dominating point to the box's centre and
/// on the dominating point pushed into the box; any tilt gives a bound, the
/// search only decides how tight it is (within 0.7 of the truth for one frame
/// five standard deviations out, tests/bounds.rs measures more).
///
/// # Errors
/// Those of [`halfspace_miss_bound`].
///
/// # Examples
/// ```
/// // One frame whose fault mean is 7σ, H = 2σ: P(|n + 7| <= 2) = Φ(-5) - Φ(-9).
/// let b = fdcert_certify::tilted_miss_lower_bound(&[1.0], &[7.0], 2.0).unwrap();
/// let truth = fdcert_gauss::prob_inside(2.0, 7.0, 1.0);
/// assert!(b.value <= truth && b.value > 0.7 * truth);
/// ```
///
/// [ref: beyond]
pub fn tilted_miss_lower_bound(beta: &[f64], means: &[f64], threshold: f64) -> Result<MissLowerBound, CertifyError> {
    let b = FaultBox::new(beta, means, threshold)?;
    Ok(b.tilted_lower(&b.halfspace()))
}

impl MissLowerBound {
    /// Lower bounds on M(k), k = 1..=`frames`: the tilt extended to the k − 1
    /// fault-free frames before the failure by zeros of a (its quadratic cost
    /// stays aᵀΣa; the frame j before the window gets the mean
    /// m_j = Σ_l β_(j+l) a_l), and Šidák's product over them:
    /// `M(k) >= M_low(1) Π_{j<k} P(|y| <= H − |m_j|)`.  Lags past `beta` enter
    /// through `tail` (a bound on |β_d|/β_0 beyond them); without it the bound
    /// is 0 where they are needed.
    ///
    /// [ref: beyond]
    pub fn table(&self, beta: &[f64], tail: Option<f64>, threshold: f64, frames: u64) -> Vec<f64> {
        let n0 = self.tilt.len();
        let sd = beta[0].sqrt();
        let gamma = 2.0 * (n0 as f64 + 2.0) * f64::EPSILON;
        let a_abs: f64 = self.tilt.iter().map(|a| a.abs()).sum();
        let factor = |mean_bound: f64| {
            let h = threshold - mean_bound;
            if h > 0.0 { prob_inside(h, 0.0, sd) * (1.0 - 1e-13) } else { 0.0 }
        };
        let tail_factor = tail.map_or(0.0, |t| factor(t * beta[0] * a_abs * (1.0 + gamma)));
        let last_lag = beta.len() - 1;
        let mut table = Vec::with_capacity(frames as usize);
        let mut m = self.value;
        for j in 1..=frames {
            table.push(m);
            if j == frames {
                break;
            }
            let j = j as usize;
            let f = if j > last_lag {
                tail_factor
            } else {
                let (mut mean, mut size, mut beyond) = (0.0, 0.0, 0.0);
                for (l, a) in self.tilt.iter().enumerate() {
                    match beta.get(j + l) {
                        Some(b) => {
                            mean += b * a;
                            size += (b * a).abs();
                        }
                        None => beyond += a.abs(),
                    }
                }
                let past = if beyond > 0.0 { tail.map_or(f64::INFINITY, |t| t * beta[0] * beyond) } else { 0.0 };
                factor(mean.abs() + gamma * size + past)
            };
            m *= f;
        }
        table
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn independent_frames_are_bounded_by_the_product_truth() {
        // β = (1, 0, 0, …): the truth is the product of the frames' stay probabilities.
        let (h, means) = (3.0, [5.0, 6.0, 4.5, 5.5]);
        let b = halfspace_miss_bound(&[1.0, 0.0, 0.0, 0.0], &means, h).unwrap();
        let truth: f64 = means.iter().map(|&m| prob_inside(h, m, 1.0)).product();
        assert!(b.value >= truth && b.halfspace < b.single_frame, "{b:?} vs {truth}");
        // The nearest point of the box is its corner (H - μ_i), at distance √Σ(μ_i - H)².
        let d: f64 = means.iter().map(|m| (m - h) * (m - h)).sum::<f64>().sqrt();
        assert!((b.halfspace / norm_sf(d) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn a_box_around_the_origin_gives_the_single_frame_bound() {
        let b = halfspace_miss_bound(&[1.0, 0.5], &[1.0, 1.0], 3.0).unwrap();
        assert_eq!(b.halfspace, 1.0);
        assert_eq!(b.value, prob_inside(3.0, 1.0, 1.0));
    }

    #[test]
    fn bad_inputs_are_named() {
        let name = |r: Result<MissBound, CertifyError>| match r {
            Err(CertifyError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[1.0], 0.0)), "threshold");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[], 1.0)), "n0");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[1.0, 2.0], 1.0)), "autocovariance lags");
        assert_eq!(name(halfspace_miss_bound(&[1.0], &[f64::NAN], 1.0)), "fault mean");
    }
}
