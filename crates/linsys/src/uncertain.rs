//! Uncertain systems Δ ⋆ M with real, diagonal, bounded Δ and one residual
//! output (seed 001 Secs. II and IV-B): the residual's autocovariances at a
//! given Δ, the pointwise envelope of the residual spectrum over the
//! uncertainty box (exact for one parameter, verified bounds by branch and
//! bound for several) and the boundary operators M⁻ and M⁺ that map it to
//! the edge of a set that contains every attainable (β0, β1) pair.

use crate::box_extremes::{Partitioned, extremes};
use crate::error::LinsysError;
use crate::lft::upper_lft;
use crate::matrix::require_schur_stable;
use crate::spectrum::{autocovariances, frequency_response};
use crate::statespace::StateSpace;
use faer::c64;
use std::f64::consts::PI;

/// Δ ⋆ M with Δ = diag(δ_1, …, δ_k), δ_i ∈ [lower_i, upper_i]: the first k
/// inputs and outputs of M are the uncertainty channels (as in
/// [`upper_lft`]); the rest of the inputs are unit-variance white noise, and
/// exactly one output remains, the residual r.
#[derive(Debug, Clone)]
pub struct UncertainSystem {
    m: StateSpace,
    ranges: Vec<(f64, f64)>,
}

/// The smallest and largest residual spectrum over the uncertainty box at
/// one frequency: φ1(ω) and φ2(ω) of seed 001 Sec. IV-B, each bracketed by a
/// bound and a value attained at a point of the box (the two are equal for
/// one parameter, where the extremes are exact).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumRange {
    /// Frequency, rad/sample.
    pub omega: f64,
    /// A lower bound on φ1(ω) = min over Δ of Φ_R(ω, Δ).
    pub lower: f64,
    /// Φ_R at `lower_at` (>= φ1(ω) >= `lower`).
    pub lower_attained: f64,
    /// The Δ of `lower_attained`.
    pub lower_at: Vec<f64>,
    /// An upper bound on φ2(ω) = max over Δ of Φ_R(ω, Δ).
    pub upper: f64,
    /// Φ_R at `upper_at` (<= φ2(ω) <= `upper`).
    pub upper_attained: f64,
    /// The Δ of `upper_attained`.
    pub upper_at: Vec<f64>,
}

/// The relative gap to which [`UncertainSystem::spectrum_range`] brackets
/// φ1 and φ2 for several parameters (of φ2, for both).
pub const SPECTRUM_RANGE_GAP: f64 = 1e-7;

/// The most sub-boxes [`UncertainSystem::spectrum_range`] splits per extreme
/// and frequency; where it is reached the bounds stand, wider than the gap.
pub const MAX_SPECTRUM_RANGE_CELLS: usize = 20_000;

/// Which boundary operator produced a point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryOperator {
    /// M⁻ of seed 001 eqs. (28)-(29): φ1 on [0, c], φ2 on [c, π]; the lower edge (least β1 for its β0).
    Lower,
    /// M⁺ (seed 001, after eq. (29), with cos(ω) dω read for "cos(w) ω dω",
    /// docs/papers/seed001.md R4): φ2 on [0, c], φ1 on [c, π]; the upper edge.
    Upper,
}

/// One point (β0, β1) = M^∓(c) on the boundary of the enlarged set Υ̃1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryPoint {
    /// The operator.
    pub operator: BoundaryOperator,
    /// The switching frequency c ∈ [0, π].
    pub c: f64,
    /// β0 = (1/π) ∫ Φ̃ dω.
    pub beta0: f64,
    /// β1 = (1/π) ∫ Φ̃ cos ω dω.
    pub beta1: f64,
}

/// φ1 and φ2 on a quadrature grid of [0, π], with the cumulative integrals
/// the boundary operators need.
#[derive(Debug, Clone)]
pub struct SpectralEnvelope {
    /// Panel ends 0 = c_0 < c_1 < … < c_P = π; the grid of c.
    pub breaks: Vec<f64>,
    /// φ1 and φ2 at the quadrature nodes (8 Gauss-Legendre nodes per panel).
    pub nodes: Vec<SpectrumRange>,
    /// cumulative[j] = (∫_0^{c_j} φ1, ∫ φ1 cos, ∫ φ2, ∫ φ2 cos).
    cumulative: Vec<[f64; 4]>,
}

/// The most uncertain parameters an [`UncertainSystem`] takes (its
/// well-posedness is checked at the 2^k corners of the ranges).
const MAX_UNCERTAIN_PARAMETERS: usize = 16;

/// Errors unless Δ ⋆ M is well posed on the whole box, not only at the
/// points an analysis grids: with Δ = diag(δ_i), row i of I − Δ D11 is
/// affine in δ_i, so det(I − Δ D11) is affine in each δ_i and takes its
/// extremes over the box at the corners; it is nonzero everywhere on the box
/// exactly when it has one sign at all 2^k corners.
fn require_well_posed(m: &StateSpace, ranges: &[(f64, f64)]) -> Result<(), LinsysError> {
    let k = ranges.len();
    let d = m.d();
    let corner = |mask: usize| -> Vec<f64> {
        ranges.iter().enumerate().map(|(i, &(lo, hi))| if (mask >> i) & 1 == 1 { hi } else { lo }).collect()
    };
    let det = |delta: &[f64]| {
        faer::Mat::from_fn(k, k, |i, j| f64::from(u8::from(i == j)) - delta[i] * d[(i, j)]).as_ref().determinant()
    };
    let dets: Vec<f64> = (0..1usize << k).map(|mask| det(&corner(mask))).collect();
    // Compared with the corner farthest from singular, so that a zero corner is named beside another.
    let reference = (0..dets.len()).fold(0, |best, i| if dets[i].abs() > dets[best].abs() { i } else { best });
    // A product that is not positive (zero, the other sign, or NaN) is a corner where the loop fails.
    let well_posed = |i: usize| (dets[i] * dets[reference]).partial_cmp(&0.0) == Some(std::cmp::Ordering::Greater);
    match (0..dets.len()).find(|&i| !well_posed(i)) {
        None => Ok(()),
        Some(i) => Err(LinsysError::IllPosedOnRanges {
            first_at: corner(reference),
            first: dets[reference],
            second_at: corner(i),
            second: dets[i],
        }),
    }
}

/// Gauss-Legendre nodes on [-1, 1] (positive half) and weights, 8 points.
const GL8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

impl UncertainSystem {
    /// Checks the partition: one range per uncertainty channel (finite,
    /// lower <= upper), at least one noise input, and exactly one residual output.
    ///
    /// # Errors
    /// [`LinsysError::InvalidParameter`] for a bad range, [`LinsysError::Signals`]
    /// for a partition M does not have.
    ///
    /// [ref: support]
    pub fn new(m: StateSpace, ranges: &[(f64, f64)]) -> Result<Self, LinsysError> {
        let k = ranges.len();
        if k == 0 {
            return Err(LinsysError::Signals("an uncertain system needs at least one uncertainty channel".into()));
        }
        for &(lo, hi) in ranges {
            if !(lo.is_finite() && hi.is_finite()) {
                let value = if lo.is_finite() { hi } else { lo };
                return Err(LinsysError::InvalidParameter { name: "delta range", value, expected: "finite" });
            }
            if lo > hi {
                return Err(LinsysError::InvalidParameter {
                    name: "delta range lower end",
                    value: lo,
                    expected: "at most the upper end",
                });
            }
        }
        if m.n_inputs() <= k {
            return Err(LinsysError::Signals(format!(
                "M has {} inputs: {k} uncertainty channels leave no noise input",
                m.n_inputs()
            )));
        }
        if m.n_outputs() != k + 1 {
            return Err(LinsysError::Signals(format!(
                "M has {} outputs; {k} uncertainty channels need exactly {} (one residual)",
                m.n_outputs(),
                k + 1
            )));
        }
        if k > MAX_UNCERTAIN_PARAMETERS {
            return Err(LinsysError::InvalidParameter {
                name: "number of uncertain parameters",
                value: k as f64,
                expected: "at most 16 (well-posedness is checked at the 2^k corners of the ranges)",
            });
        }
        require_well_posed(&m, ranges)?;
        Ok(UncertainSystem { m, ranges: ranges.to_vec() })
    }

    /// The interconnection M.
    ///
    /// [ref: support]
    pub fn m(&self) -> &StateSpace {
        &self.m
    }

    /// The interval of each uncertain parameter.
    ///
    /// [ref: support]
    pub fn ranges(&self) -> &[(f64, f64)] {
        &self.ranges
    }

    /// Δ ⋆ M at `delta` (seed 001 eq. (3)), from noise to residual.
    ///
    /// # Errors
    /// [`LinsysError::InvalidParameter`] if a δ is outside its range or the
    /// wrong number is given; those of [`upper_lft`].
    ///
    /// [ref: seed001 eq. (3)]
    pub fn at(&self, delta: &[f64]) -> Result<StateSpace, LinsysError> {
        if delta.len() != self.ranges.len() {
            return Err(LinsysError::InvalidParameter {
                name: "number of delta values",
                value: delta.len() as f64,
                expected: "one per uncertainty channel",
            });
        }
        for (&d, &(lo, hi)) in delta.iter().zip(&self.ranges) {
            if d.is_nan() || d < lo || d > hi {
                return Err(LinsysError::InvalidParameter { name: "delta", value: d, expected: "inside its range" });
            }
        }
        upper_lft(&self.m, delta)
    }

    /// β_l(Δ) = E[r_k r_{k+l}], l = 0..=max_lag, of the stationary residual
    /// (seed 001 eq. (6), by the state-space route of [`autocovariances`]).
    ///
    /// # Errors
    /// [`LinsysError::NotStable`] if Δ ⋆ M is not stable at `delta` (the
    /// paper assumes robust stability); those of [`UncertainSystem::at`].
    ///
    /// [ref: seed001 eq. (6)]
    pub fn residual_autocovariances(&self, delta: &[f64], max_lag: usize) -> Result<Vec<f64>, LinsysError> {
        let sys = self.at(delta)?;
        Ok(autocovariances(&sys, max_lag)?.into_iter().map(|b| b[(0, 0)]).collect())
    }

    /// The residual spectrum Φ_R(ω, Δ) = |T(e^{jω}, Δ)|² (seed 001 eq. (4)).
    ///
    /// # Errors
    /// Those of [`UncertainSystem::at`] and [`frequency_response`].
    ///
    /// [ref: seed001 eq. (4)]
    pub fn residual_spectrum(&self, delta: &[f64], omegas: &[f64]) -> Result<Vec<f64>, LinsysError> {
        let sys = self.at(delta)?;
        Ok(frequency_response(&sys, omegas)?
            .iter()
            .map(|t| (0..t.ncols()).map(|j| t[(0, j)].norm_sqr()).sum())
            .collect())
    }

    /// φ1(ω) and φ2(ω): exactly for one uncertain parameter, bracketed to
    /// [`SPECTRUM_RANGE_GAP`] by a verified branch and bound for several.
    ///
    /// # Formula (one parameter)
    /// # Formula
    /// With M's frequency response partitioned by the Δ channel,
    /// T(δ) = (M22 + (M21 M12 - M22 M11) δ)/(1 - M11 δ), so Φ_R(ω, δ) is a
    /// ratio of two quadratics in δ, N(δ)/D(δ).  N'D - ND' is a quadratic (the
    /// cubic terms cancel): the extremes over [lower, upper] are at the ends
    /// or at its real roots inside, where Φ_R is evaluated directly as
    /// Σ|α_i + β_i δ|² / |1 - M11 δ|².
    ///
    ///
    /// # Several parameters
    /// The branch and bound of the crate's `box_extremes` module: on each
    /// sub-box Φ_R is bounded by a second-order expansion of T(Δ) about the
    /// centre with a proven remainder; the sub-box with the weakest bound is
    /// split until the bound is within [`SPECTRUM_RANGE_GAP`] of φ2 of a
    /// value attained at a point.  `lower` and `upper` are bounds on every
    /// input (up to the rounding of M's frequency response); only their
    /// tightness depends on the gap and the cell budget.
    ///
    /// # Errors
    /// [`LinsysError::IllPosed`] if I − M11(e^{jω}) Δ is singular in the box.
    ///
    /// [ref: seed001 Sec. IV-B]
    pub fn spectrum_range(&self, omega: f64) -> Result<SpectrumRange, LinsysError> {
        let t = frequency_response(&self.m, &[omega])?.remove(0);
        let [(lo, hi)] = self.ranges[..] else {
            let e = extremes(
                &Partitioned::new(&t, self.ranges.len()),
                &self.ranges,
                SPECTRUM_RANGE_GAP,
                MAX_SPECTRUM_RANGE_CELLS,
            )?;
            return Ok(SpectrumRange {
                omega,
                lower: e.lower,
                lower_attained: e.lower_attained.0,
                lower_at: e.lower_attained.1,
                upper: e.upper,
                upper_attained: e.upper_attained.0,
                upper_at: e.upper_attained.1,
            });
        };
        let m11 = t[(0, 0)];
        let m21 = t[(1, 0)];
        let noise = 1..t.ncols();
        let alpha: Vec<c64> = noise.clone().map(|j| t[(1, j)]).collect();
        let beta: Vec<c64> = noise.map(|j| m21 * t[(0, j)] - t[(1, j)] * m11).collect();
        let value = |d: f64| -> f64 {
            let num: f64 = alpha.iter().zip(&beta).map(|(&a, &b)| (a + b * d).norm_sqr()).sum();
            num / (c64::new(1.0, 0.0) - m11 * d).norm_sqr()
        };
        let n0: f64 = alpha.iter().map(|a| a.norm_sqr()).sum();
        let n1: f64 = 2.0 * alpha.iter().zip(&beta).map(|(a, b)| (a.conj() * b).re).sum::<f64>();
        let n2: f64 = beta.iter().map(|b| b.norm_sqr()).sum();
        let (d1, d2) = (-2.0 * m11.re, m11.norm_sqr());
        // The denominator |1 - M11 δ|² must stay away from 0 on the range.
        let dmin = [lo, hi, if d2 > 0.0 { (-d1 / (2.0 * d2)).clamp(lo, hi) } else { lo }]
            .iter()
            .map(|&d| 1.0 + d1 * d + d2 * d * d)
            .fold(f64::INFINITY, f64::min);
        if dmin.is_nan() || dmin <= 1e-14 {
            return Err(LinsysError::IllPosed {
                what: "Δ ⋆ M on the uncertainty range",
                loop_gain: "M11 Δ",
                rcond: dmin,
            });
        }
        let (q0, q1, q2) = (n1 - n0 * d1, 2.0 * (n2 - n0 * d2), n2 * d1 - n1 * d2);
        let mut candidates = vec![lo, hi];
        candidates.extend(quadratic_roots(q2, q1, q0).into_iter().filter(|&d| d > lo && d < hi));
        let (mut lower, mut upper) = ((f64::INFINITY, lo), (f64::NEG_INFINITY, lo));
        for d in candidates {
            let v = value(d);
            if v < lower.0 {
                lower = (v, d);
            }
            if v > upper.0 {
                upper = (v, d);
            }
        }
        Ok(SpectrumRange {
            omega,
            lower: lower.0,
            lower_attained: lower.0,
            lower_at: vec![lower.1],
            upper: upper.0,
            upper_attained: upper.0,
            upper_at: vec![upper.1],
        })
    }

    /// φ1 and φ2 on `panels` panels of [0, π] with 8 Gauss-Legendre nodes
    /// each (the bounds of [`UncertainSystem::spectrum_range`]: the lower and
    /// upper envelopes are never inside the true ones).  The panel ends
    /// equidistribute a density with a Lorentzian of width 1 - |p| at the
    /// angle of every pole p of Δ ⋆ M at the centre of the box and its
    /// corners (for more than four parameters: the ends of each axis through
    /// the centre), so lightly damped modes get the resolution their narrow
    /// spectral peaks need.
    ///
    /// # Errors
    /// [`LinsysError::InvalidParameter`] for fewer than 2 panels; those of
    /// [`UncertainSystem::spectrum_range`]; [`LinsysError::NotStable`] if
    /// Δ ⋆ M is unstable at an end or the middle of the range.
    ///
    /// [ref: seed001 Sec. IV-B]
    pub fn spectral_envelope(&self, panels: usize) -> Result<SpectralEnvelope, LinsysError> {
        if panels < 2 {
            return Err(LinsysError::InvalidParameter { name: "panels", value: panels as f64, expected: "at least 2" });
        }
        let mut peaks = Vec::new();
        for d in self.mesh_points() {
            let sys = self.at(&d)?;
            require_schur_stable("A of Δ ⋆ M", sys.a())?;
            if sys.n_states() > 0 {
                let eig = sys.a().eigenvalues().map_err(|_| LinsysError::Decomposition {
                    what: "A of Δ ⋆ M",
                    decomposition: "eigenvalue iteration",
                })?;
                for z in eig {
                    let r = z.re.hypot(z.im);
                    peaks.push((z.im.atan2(z.re).abs(), (1.0 - r).max(1e-6)));
                }
            }
        }
        let breaks = graded_mesh(&peaks, panels);
        let mut nodes = Vec::with_capacity(8 * panels);
        let mut cumulative = vec![[0.0; 4]];
        for w in breaks.windows(2) {
            let (c, h) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            let mut acc = *cumulative.last().expect("starts with zeros");
            for &(x, wt) in &GL8 {
                for omega in [c - h * x, c + h * x] {
                    let r = self.spectrum_range(omega)?;
                    let (wc, cos) = (wt * h, omega.cos());
                    acc[0] += wc * r.lower;
                    acc[1] += wc * r.lower * cos;
                    acc[2] += wc * r.upper;
                    acc[3] += wc * r.upper * cos;
                    nodes.push(r);
                }
            }
            cumulative.push(acc);
        }
        Ok(SpectralEnvelope { breaks, nodes, cumulative })
    }

    /// The box's centre and corners (for more than four parameters, the
    /// centre and the two ends of each axis through it).
    fn mesh_points(&self) -> Vec<Vec<f64>> {
        let k = self.ranges.len();
        let center: Vec<f64> = self.ranges.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
        let mut points = vec![center.clone()];
        if k <= 4 {
            points.extend((0..1usize << k).map(|bits| {
                self.ranges.iter().enumerate().map(|(i, &(lo, hi))| if bits >> i & 1 == 1 { hi } else { lo }).collect()
            }));
        } else {
            for (i, &(lo, hi)) in self.ranges.iter().enumerate() {
                for end in [lo, hi] {
                    let mut p = center.clone();
                    p[i] = end;
                    points.push(p);
                }
            }
        }
        points
    }
}

/// Real roots of a x² + b x + c (a may be 0), without cancellation.
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    let scale = a.abs().max(b.abs()).max(c.abs());
    if scale == 0.0 {
        return Vec::new();
    }
    if a.abs() <= 1e-14 * scale {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 { vec![0.0] } else { vec![q / a, c / q] }
}

/// Panel ends on [0, π] that equidistribute 1/π + Σ_p Lorentzian(θ_p, d_p).
fn graded_mesh(peaks: &[(f64, f64)], panels: usize) -> Vec<f64> {
    let cdf = |w: f64| -> f64 {
        w / PI + peaks.iter().map(|&(theta, d)| (((w - theta) / d).atan() + (theta / d).atan()) / PI).sum::<f64>()
    };
    let total = cdf(PI);
    let mut out = Vec::with_capacity(panels + 1);
    out.push(0.0);
    for j in 1..panels {
        let target = total * j as f64 / panels as f64;
        let (mut a, mut b) = (0.0, PI);
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if cdf(m) < target { a = m } else { b = m }
        }
        out.push(0.5 * (a + b));
    }
    out.push(PI);
    out
}

impl SpectralEnvelope {
    /// Γ_l = (1/π) ∫_0^π φ2(ω) cos(lω) dω, l = 0..=max_lag: the cosine moments
    /// of the upper envelope, on this grid's quadrature.  For any real v,
    /// vᵀΣ(δ)v = (1/π) ∫ |V(e^{jω})|² Φ_R(ω, δ) dω <= Σ_l c_l Γ_l with
    /// c_0 = Σ v_i², c_l = 2 Σ_i v_i v_{i+l}, for every δ in the range (|V|² >= 0 and
    /// Φ_R <= φ2 at every ω), up to the quadrature error: the variance of any
    /// linear functional of the residual, bounded over the uncertainty.
    ///
    /// [ref: seed001 Sec. IV-B]
    pub fn upper_autocovariances(&self, max_lag: usize) -> Vec<f64> {
        let mut out = vec![0.0; max_lag + 1];
        let mut nodes = self.nodes.iter();
        for w in self.breaks.windows(2) {
            let h = 0.5 * (w[1] - w[0]);
            for &(_, wt) in &GL8 {
                for _ in 0..2 {
                    let r = nodes.next().expect("8 nodes per panel");
                    for (l, o) in out.iter_mut().enumerate() {
                        *o += wt * h * r.upper * (l as f64 * r.omega).cos();
                    }
                }
            }
        }
        out.iter().map(|v| v / PI).collect()
    }

    /// [β0_min, β0_max] = [(1/π) ∫ φ1, (1/π) ∫ φ2] (seed 001 eq. (30)).  The
    /// upper end bounds the worst-case variance β0* of eq. (14) from above
    /// (every Φ_R(·, δ) lies below φ2), up to the quadrature error.
    ///
    /// [ref: seed001 eq. (14); seed001 eq. (30)]
    pub fn beta0_range(&self) -> (f64, f64) {
        let last = self.cumulative.last().expect("at least one panel");
        (last[0] / PI, last[2] / PI)
    }

    /// M⁻(c) and M⁺(c) at every panel end c (seed 001 eqs. (28)-(29) and the
    /// M⁺ analogue); by Lemma 4 they trace the lower and upper edges of Υ̃1.
    ///
    /// [ref: seed001 eqs. (28)-(29)]
    pub fn boundary(&self) -> Vec<BoundaryPoint> {
        let total = *self.cumulative.last().expect("at least one panel");
        let mut out = Vec::with_capacity(2 * self.breaks.len());
        for (&c, cum) in self.breaks.iter().zip(&self.cumulative) {
            out.push(BoundaryPoint {
                operator: BoundaryOperator::Lower,
                c,
                beta0: (cum[0] + (total[2] - cum[2])) / PI,
                beta1: (cum[1] + (total[3] - cum[3])) / PI,
            });
            out.push(BoundaryPoint {
                operator: BoundaryOperator::Upper,
                c,
                beta0: (cum[2] + (total[0] - cum[0])) / PI,
                beta1: (cum[3] + (total[1] - cum[1])) / PI,
            });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    /// M: x⁺ = 0.5 x + w_Δ + n, z = x, r = x + n: closing w_Δ = δ z gives
    /// x⁺ = (0.5 + δ) x + n, r = x + n.
    fn first_order() -> UncertainSystem {
        let m = StateSpace::new(
            mat![[0.5]].as_ref(),
            mat![[1.0, 1.0]].as_ref(),
            mat![[1.0], [1.0]].as_ref(),
            mat![[0.0, 0.0], [0.0, 1.0]].as_ref(),
            1.0,
        )
        .unwrap();
        UncertainSystem::new(m, &[(-0.2, 0.3)]).unwrap()
    }

    #[test]
    fn spectrum_range_matches_a_dense_search() {
        let sys = first_order();
        for omega in [0.0, 0.3, 1.0, 2.5, PI] {
            let r = sys.spectrum_range(omega).unwrap();
            let grid: Vec<f64> = (0..=2000).map(|i| -0.2 + 0.5 * f64::from(i) / 2000.0).collect();
            let vals: Vec<f64> = grid.iter().map(|&d| sys.residual_spectrum(&[d], &[omega]).unwrap()[0]).collect();
            let (mn, mx) = vals.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            assert!(r.lower <= mn * (1.0 + 1e-12) && r.lower >= mn * (1.0 - 1e-5), "ω={omega}: {r:?} vs {mn}");
            assert!(r.upper >= mx * (1.0 - 1e-12) && r.upper <= mx * (1.0 + 1e-5), "ω={omega}: {r:?} vs {mx}");
        }
    }

    #[test]
    fn boundary_ends_are_the_envelope_integrals() {
        let sys = first_order();
        let env = sys.spectral_envelope(64).unwrap();
        let (b0_lo, b0_hi) = env.beta0_range();
        let pts = env.boundary();
        // M⁻(0) integrates φ2 everywhere, M⁻(π) φ1 (docs/papers/seed001.md R3).
        assert!((pts[0].beta0 - b0_hi).abs() < 1e-14 * b0_hi);
        assert!((pts[pts.len() - 2].beta0 - b0_lo).abs() < 1e-14 * b0_hi);
        // Every sampled (β0(δ), β1(δ)) lies between the two edges.
        for i in 0..=10 {
            let d = -0.2 + 0.05 * f64::from(i);
            let beta = sys.residual_autocovariances(&[d], 1).unwrap();
            assert!(beta[0] <= b0_hi * (1.0 + 1e-10) && beta[0] >= b0_lo * (1.0 - 1e-10), "δ={d}: {beta:?}");
        }
    }

    #[test]
    fn upper_autocovariances_bound_every_quadratic_form() {
        // For random v and every sampled δ: vᵀΣ(δ)v <= Σ_l c_l Γ_l (Γ_0 is β0_max).
        let sys = first_order();
        let env = sys.spectral_envelope(256).unwrap();
        let gamma = env.upper_autocovariances(5);
        assert!((gamma[0] - env.beta0_range().1).abs() < 1e-13 * gamma[0]);
        let vs = [[1.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1.0, -1.0, 0.5, 0.2, -0.3, 0.1], [0.3, 0.3, 0.3, 0.3, 0.3, 0.3]];
        for v in vs {
            let bound: f64 = (0..6)
                .map(|l| {
                    let c: f64 = (0..6 - l).map(|i| v[i] * v[i + l]).sum();
                    (if l == 0 { c } else { 2.0 * c }) * gamma[l]
                })
                .sum();
            for i in 0..=20 {
                let d = -0.2 + 0.025 * f64::from(i);
                let beta = sys.residual_autocovariances(&[d], 5).unwrap();
                let form: f64 = (0..6).map(|a| (0..6).map(|b| v[a] * beta[a.abs_diff(b)] * v[b]).sum::<f64>()).sum();
                assert!(form <= bound * (1.0 + 1e-10), "δ={d}, v={v:?}: {form} > {bound}");
            }
        }
    }

    /// det(I − Δ D11) is checked over the whole box, not at grid points: it vanishes at δ = 0.5 for
    /// D11 = 2 (between any grid's points but its own), and at δ1 δ2 = 1 for the two-parameter
    /// cross coupling, inside boxes whose edges are well posed except at one corner.
    #[test]
    fn loops_ill_posed_inside_the_ranges_are_refused() {
        let one = |d11: f64| {
            StateSpace::new(
                mat![[0.5]].as_ref(),
                mat![[0.1, 1.0]].as_ref(),
                mat![[0.1], [1.0]].as_ref(),
                mat![[d11, 0.0], [0.0, 1.0]].as_ref(),
                1.0,
            )
            .unwrap()
        };
        let e = UncertainSystem::new(one(2.0), &[(-1.0, 1.0)]).unwrap_err();
        assert!(matches!(e, LinsysError::IllPosedOnRanges { first: 3.0, second: -1.0, .. }), "{e}");
        assert!(e.to_string().contains("Δ = [1.0]"), "{e}");
        // Well posed on either side of the singular δ, where the determinant has one sign.
        for range in [(-1.0, 0.4), (0.6, 1.0)] {
            assert!(UncertainSystem::new(one(2.0), &[range]).is_ok(), "{range:?}");
        }
        let cross = |delta: (f64, f64)| {
            let m = StateSpace::new(
                mat![[0.5]].as_ref(),
                mat![[0.1, 0.1, 1.0]].as_ref(),
                mat![[0.1], [0.1], [1.0]].as_ref(),
                mat![[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]].as_ref(),
                1.0,
            )
            .unwrap();
            UncertainSystem::new(m, &[delta, delta])
        };
        // det = 1 − δ1 δ2: -3 at the corner (2, 2), 0 at (1, 1), positive on [-0.9, 0.9]².
        assert!(matches!(cross((0.0, 2.0)), Err(LinsysError::IllPosedOnRanges { .. })));
        assert!(matches!(cross((-1.0, 1.0)), Err(LinsysError::IllPosedOnRanges { second: 0.0, .. })));
        assert!(cross((-0.9, 0.9)).is_ok());
    }

    #[test]
    fn bad_partitions_are_named() {
        let sys = first_order();
        assert!(matches!(UncertainSystem::new(sys.m().clone(), &[]), Err(LinsysError::Signals(_))));
        assert!(matches!(
            UncertainSystem::new(sys.m().clone(), &[(1.0, 0.0)]),
            Err(LinsysError::InvalidParameter { name: "delta range lower end", .. })
        ));
        assert!(matches!(sys.at(&[0.5]), Err(LinsysError::InvalidParameter { name: "delta", .. })));
        assert!(matches!(
            UncertainSystem::new(sys.m().clone(), &[(0.0, 0.1), (0.0, 0.1)]),
            Err(LinsysError::Signals(_))
        ));
    }
}
