//! Threshold design for the duplex system with the threshold test of seed
//! 002 Sec. 4.1: P_S,N as a function of H/σ for a fault f/σ (Fig. 3), the
//! optimum and how flat it is (Fig. 4), and ROC curves (Fig. 5).

use crate::duplex::{ExactTerms, RegroupedTerms, closed_form};
use crate::error::ReliabilityError;
use crate::failure::FailureTime;
use crate::fdi::{FdiPerformance, SingleFrame, threshold_test};
use serde::Serialize;

/// Grid step in H/σ of the search for the optimum before refinement.
const GRID_STEP: f64 = 0.01;

/// The largest |f/σ| [`ThresholdDuplex::optimize`] searches (10⁵ grid points).
pub const MAX_OPTIMIZED_FAULT: f64 = 1000.0;
/// The flat interval is where P_S,N is within this factor of its minimum.
const FLAT_FACTOR: f64 = 1.01;
/// Golden sections and the flat interval's ends, in H/σ.
const SEARCH_TOL: f64 = 1e-9;

/// A duplex system with geometric actuator failures and IID threshold
/// decisions: everything of seed 002 Sec. 5 but the threshold and the fault.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThresholdDuplex {
    /// Per-frame failure probability of the primary actuator.
    pub q1: f64,
    /// Per-frame failure probability of the backup actuator.
    pub q2: f64,
    /// Consecutive bad frames that make a system failure, N0.
    pub n0: u64,
    /// Window length N in frames.
    pub n: u64,
}

/// Everything the analysis yields at one threshold.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThresholdEvaluation {
    /// H/σ.
    pub h_over_sigma: f64,
    /// Single-frame P_F and P_D (eqs. (30)-(31)).
    pub single: SingleFrame,
    /// P̂_F, the N-step false alarm probability (eq. (19)).
    pub p_f_hat: f64,
    /// P̂_D, the N0-step detection probability (eq. (20)).
    pub p_d_hat: f64,
    /// The terms of eq. (14).
    pub terms: ExactTerms,
    /// The terms of eq. (16).
    pub regrouped: RegroupedTerms,
    /// P_S,N.
    pub p_system: f64,
}

/// The threshold that minimises P_S,N for one fault level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Optimum {
    /// The analysis at the minimising threshold H*.
    pub at: ThresholdEvaluation,
    /// The interval of H/σ where P_S,N <= 1.01 P*: where it is wide, the
    /// argmin alone means little.
    pub flat_interval: (f64, f64),
}

/// One point of a single-frame and an N-step ROC curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RocPoint {
    /// H/σ.
    pub h_over_sigma: f64,
    /// Single-frame P_F.
    pub p_f: f64,
    /// Single-frame P_D.
    pub p_d: f64,
    /// N-step P̂_F.
    pub p_f_hat: f64,
    /// N0-step P̂_D.
    pub p_d_hat: f64,
}

impl ThresholdDuplex {
    /// Validates the parameters.
    ///
    /// # Errors
    /// `q1`, `q2` outside [0, 1], `n0 = 0` or `n = 0`.
    ///
    /// [ref: support]
    pub fn new(q1: f64, q2: f64, n0: u64, n: u64) -> Result<Self, ReliabilityError> {
        FailureTime::geometric(q1, n)?;
        FailureTime::geometric(q2, n)?;
        if n0 == 0 {
            return Err(ReliabilityError::InvalidParameter { name: "n0", value: 0.0, expected: "at least 1 frame" });
        }
        Ok(ThresholdDuplex { q1, q2, n0, n })
    }

    /// The analysis at threshold H/σ for fault f/σ (closed form, O(log N)).
    ///
    /// # Errors
    /// A negative or NaN threshold, a non-finite fault.
    ///
    /// [ref: seed002 eqs. (22)-(24)]
    pub fn evaluate(&self, h_over_sigma: f64, f_over_sigma: f64) -> Result<ThresholdEvaluation, ReliabilityError> {
        let single = threshold_test(h_over_sigma, f_over_sigma)?;
        let terms = closed_form(self.q1, self.q2, single.p_f, single.p_d, self.n0, self.n)?;
        let primary = FailureTime::geometric(self.q1, self.n)?;
        let backup = FailureTime::geometric(self.q2, self.n)?;
        let fdi = FdiPerformance::iid(single, self.n0, self.n)?;
        let (p_f_hat, p_d_hat) = (fdi.false_alarm(), fdi.detection());
        let regrouped = RegroupedTerms {
            both_fail: primary.fails_within() * backup.fails_within(),
            false_alarm_backup_fails: terms.false_alarm,
            missed_backup_healthy: terms.missed_detection * backup.survives(),
        };
        Ok(ThresholdEvaluation { h_over_sigma, single, p_f_hat, p_d_hat, terms, regrouped, p_system: terms.p_system() })
    }

    fn p_system(&self, h: f64, f: f64) -> f64 {
        self.evaluate(h, f).map_or(f64::INFINITY, |e| e.p_system)
    }

    /// The threshold H* that minimises P_S,N for fault f/σ, searched on
    /// H/σ in [0, |f/σ| + 12] (beyond it P_F is below 1e-32 and P_S,N only
    /// grows), on a grid of 0.01 refined by golden sections to 1e-9, with the
    /// flat interval where P_S,N <= 1.01 P* located to 1e-9 by bisection.
    ///
    /// # Errors
    /// A non-finite fault, or |f/σ| above [`MAX_OPTIMIZED_FAULT`] (the grid
    /// would have |f/σ|/0.01 points).
    ///
    /// [ref: seed002 Sec. 5.3; seed002 Fig. 4]
    pub fn optimize(&self, f_over_sigma: f64) -> Result<Optimum, ReliabilityError> {
        self.evaluate(0.0, f_over_sigma)?;
        if f_over_sigma.abs() > MAX_OPTIMIZED_FAULT {
            return Err(ReliabilityError::InvalidParameter {
                name: "f/σ",
                value: f_over_sigma,
                expected: "at most 1000 in magnitude for the threshold search (its grid grows with |f/σ|; beyond \
                           about 40 detection is certain in double precision): give the threshold instead",
            });
        }
        let f = f_over_sigma;
        let top = f.abs() + 12.0;
        let steps = (top / GRID_STEP).ceil() as usize;
        let grid: Vec<f64> = (0..=steps).map(|i| i as f64 * GRID_STEP).collect();
        let values: Vec<f64> = grid.iter().map(|&h| self.p_system(h, f)).collect();
        let found = minimize_threshold(&grid, &values, |h| Ok(self.p_system(h, f)), SEARCH_TOL, FLAT_FACTOR)?;
        let at = self.evaluate(found.h_star, f)?;
        Ok(Optimum { at, flat_interval: found.flat_interval })
    }

    /// Single-frame and N-step ROC points at the given thresholds.
    ///
    /// # Errors
    /// A negative threshold or a non-finite fault.
    ///
    /// [ref: seed002 Fig. 5]
    pub fn roc(&self, f_over_sigma: f64, thresholds: &[f64]) -> Result<Vec<RocPoint>, ReliabilityError> {
        thresholds
            .iter()
            .map(|&h| {
                let e = self.evaluate(h, f_over_sigma)?;
                Ok(RocPoint {
                    h_over_sigma: h,
                    p_f: e.single.p_f,
                    p_d: e.single.p_d,
                    p_f_hat: e.p_f_hat,
                    p_d_hat: e.p_d_hat,
                })
            })
            .collect()
    }
}

/// Where P_S,N is least on a threshold grid, refined: see [`minimize_threshold`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThresholdMinimum {
    /// The minimising threshold.
    pub h_star: f64,
    /// P_S,N there.
    pub value: f64,
    /// Where P_S,N <= `flat_factor` × its minimum (grid ends where it reaches them).
    pub flat_interval: (f64, f64),
}

/// The threshold design of seed 002 Sec. 5.3 for any P_S,N(H): the grid
/// minimum of `values` (P_S,N sampled at `grid`, ascending), refined by
/// golden sections on ln P_S,N between its grid neighbours to `tol`, and the
/// interval where P_S,N <= `flat_factor` P* located to `tol` by bisection
/// from the grid.  `f` evaluates P_S,N off the grid; its error stops the search.
///
/// # Errors
/// Those of `f`.
///
/// [ref: seed002 Sec. 5.3]
pub fn minimize_threshold<E>(
    grid: &[f64],
    values: &[f64],
    f: impl Fn(f64) -> Result<f64, E>,
    tol: f64,
    flat_factor: f64,
) -> Result<ThresholdMinimum, E> {
    let steps = grid.len() - 1;
    let best = (0..values.len()).fold(0, |b, i| if values[i] < values[b] { i } else { b });
    let (a, b) = (grid[best.saturating_sub(1)], grid[(best + 1).min(steps)]);
    let h_star = golden_min(|h| Ok(f(h)?.max(f64::MIN_POSITIVE).ln()), a, b, tol)?;
    let value = f(h_star)?;
    let limit = flat_factor * value;
    let inside = |h: f64| Ok(f(h)? <= limit);
    let mut left = best;
    while left > 0 && values[left - 1] <= limit {
        left -= 1;
    }
    let mut right = best;
    while right < steps && values[right + 1] <= limit {
        right += 1;
    }
    let flat_lo = if left == 0 { grid[0] } else { bisect(&inside, grid[left - 1], grid[left], tol)? };
    let flat_hi = if right == steps { grid[steps] } else { bisect(&inside, grid[right + 1], grid[right], tol)? };
    Ok(ThresholdMinimum { h_star, value, flat_interval: (flat_lo.min(h_star), flat_hi.max(h_star)) })
}

/// Golden-section minimum of `g` on [a, b], to `tol`.
fn golden_min<E>(g: impl Fn(f64) -> Result<f64, E>, mut a: f64, mut b: f64, tol: f64) -> Result<f64, E> {
    const R: f64 = 0.618_033_988_749_894_8;
    let mut c = b - R * (b - a);
    let mut d = a + R * (b - a);
    let (mut gc, mut gd) = (g(c)?, g(d)?);
    while b - a > tol {
        if gc <= gd {
            b = d;
            d = c;
            gd = gc;
            c = b - R * (b - a);
            gc = g(c)?;
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + R * (b - a);
            gd = g(d)?;
        }
    }
    Ok(0.5 * (a + b))
}

/// The boundary between `outside` (predicate false) and `inside` (true), to `tol`.
fn bisect<E>(pred: &impl Fn(f64) -> Result<bool, E>, mut outside: f64, mut inside: f64, tol: f64) -> Result<f64, E> {
    while (inside - outside).abs() > tol {
        let m = 0.5 * (inside + outside);
        if pred(m)? {
            inside = m;
        } else {
            outside = m;
        }
    }
    Ok(inside)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> ThresholdDuplex {
        let q = -(-0.01f64 / 3.6e6).exp_m1();
        ThresholdDuplex::new(q, q, 20, 360_000).unwrap()
    }

    #[test]
    fn optimum_is_a_minimum_and_inside_its_flat_interval() {
        let d = paper();
        let opt = d.optimize(3.5).unwrap();
        let h = opt.at.h_over_sigma;
        for dh in [-0.05, 0.05] {
            assert!(d.p_system(h + dh, 3.5) >= opt.at.p_system);
        }
        let (lo, hi) = opt.flat_interval;
        assert!(lo <= h && h <= hi);
        assert!(d.p_system(lo - 1e-3, 3.5) > FLAT_FACTOR * opt.at.p_system);
        assert!(d.p_system(hi + 1e-3, 3.5) > FLAT_FACTOR * opt.at.p_system);
    }

    #[test]
    fn roc_is_monotone() {
        let pts = paper().roc(3.5, &[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        for w in pts.windows(2) {
            assert!(w[1].p_f < w[0].p_f && w[1].p_d < w[0].p_d && w[1].p_f_hat <= w[0].p_f_hat);
        }
    }
}
