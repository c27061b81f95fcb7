//! Worst-case N-frame false alarm probability of a threshold test on the
//! residual of an uncertain system Δ ⋆ M (seed 001, Secs. III-IV): the
//! bounds at one Δ, the worst case over a grid of Δ (refined locally), and
//! the spectral-envelope bound α_N^(2) that holds for every Δ at once.
//!
//! It stands on both ground-floor crates: the systems from fdcert-linsys
//! ([`UncertainSystem`]), the probabilities from fdcert-gauss.

use fdcert_gauss::{
    GaussError, extended_sidak_bound, prob_outside, sidak_bound, third_order_sidak_bound, union_lower_bound,
};
use fdcert_linsys::{BoundaryOperator, BoundaryPoint, LinsysError, UncertainSystem};

/// What went wrong in a worst-case analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorstCaseError {
    /// The system (or a Δ in its range) is not usable.
    #[error(transparent)]
    System(#[from] LinsysError),
    /// A bound's parameters are outside its domain.
    #[error(transparent)]
    Bound(#[from] GaussError),
    /// An analysis option is out of range.
    #[error("invalid {name} = {value:?}: must be {expected}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The condition it must satisfy.
        expected: &'static str,
    },
    /// The envelope bound did not settle to the tolerance within the panel limit.
    #[error(
        "the envelope bound changed by {change:e} (relative) between the last two grids of {panels} panels, above the tolerance {tol:e}"
    )]
    NotConverged {
        /// Last relative change.
        change: f64,
        /// Panels of the last grid.
        panels: usize,
        /// Requested tolerance.
        tol: f64,
    },
}

/// The threshold test and window the bounds are for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Test {
    /// T of |r_k| > T.
    pub threshold: f64,
    /// N, frames in the window (3.6e5: one hour at 100 Hz).
    pub frames: u64,
}

/// Residual statistics and the three bounds at one Δ.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundsAtDelta {
    /// The uncertain parameters.
    pub delta: Vec<f64>,
    /// β0(Δ), the residual variance (seed 001 eq. (6), l = 0).
    pub beta0: f64,
    /// β1(Δ), the lag-one covariance.
    pub beta1: f64,
    /// β2(Δ), the lag-two covariance (for the third-order bound).
    pub beta2: f64,
    /// P1(Δ) = P(|r| > T), eq. (7) with β0 read as a variance (docs/papers/seed001.md R1).
    pub p1: f64,
    /// Sidak's bound 1 - Q1^N, eq. (17).
    pub sidak: f64,
    /// The extended Sidak bound 1 - (Q2/Q1)^(N-2) Q2, eq. (20).
    pub extended_sidak: f64,
}

impl BoundsAtDelta {
    /// The third-order bound 1 - (Q3/Q2)^(N-3) Q3 at this Δ (beyond the paper:
    /// its ref. \[9\]; a trivariate computation, about 2 ms).
    ///
    /// # Errors
    /// Those of [`third_order_sidak_bound`] (N < 3 among them).
    ///
    /// [ref: seed001 Sec. IV-B]
    pub fn third_order(&self, test: Test) -> Result<f64, WorstCaseError> {
        Ok(third_order_sidak_bound(self.beta0, self.beta1, self.beta2, test.threshold, test.frames)?)
    }
}

/// The bounds at one Δ (seed 001 eqs. (7), (17), (20)).
///
/// # Errors
/// A Δ outside its range, an unstable Δ ⋆ M, a threshold that is not
/// positive, N < 2.
///
/// [ref: seed001 eq. (7); seed001 eq. (17); seed001 eq. (20)]
pub fn bounds_at(sys: &UncertainSystem, delta: &[f64], test: Test) -> Result<BoundsAtDelta, WorstCaseError> {
    let beta = sys.residual_autocovariances(delta, 2)?;
    let (beta0, beta1, beta2) = (beta[0], beta[1], beta[2]);
    let extended = extended_sidak_bound(beta0, beta1, test.threshold, test.frames)?;
    let p1 = prob_outside(test.threshold, 0.0, beta0.sqrt());
    let sidak = sidak_bound(p1, test.frames)?;
    Ok(BoundsAtDelta { delta: delta.to_vec(), beta0, beta1, beta2, p1, sidak, extended_sidak: extended })
}

/// How a worst-case analysis grids and refines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Grid points per uncertain parameter, ends included (>= 2).
    pub grid_points: usize,
    /// Golden-section refinement of the largest extended bound between its grid neighbours.
    pub refine: bool,
    /// Relative change of α_N^(2) between two successive doublings of the
    /// frequency grid at which the envelope bound is accepted.
    pub envelope_tol: f64,
    /// First frequency grid, panels.
    pub envelope_panels: usize,
    /// Largest frequency grid, panels.
    pub max_envelope_panels: usize,
    /// The branch and bound stops once its upper end is at most (1 + this)
    /// times its lower end.
    pub worst_case_tol: f64,
    /// The most cells the branch and bound evaluates.
    pub max_cells: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            grid_points: 101,
            refine: true,
            envelope_tol: 1e-6,
            envelope_panels: 64,
            max_envelope_panels: 16_384,
            worst_case_tol: 0.1,
            max_cells: 400,
        }
    }
}

/// The spectral-envelope bound α_N^(2) of seed 001 Sec. IV-B.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvelopeBound {
    /// α_N^(2) = 1 - min over the boundary of γ_N^(2) >= P_N*.
    pub alpha_n2: f64,
    /// The boundary point that attains it.
    pub attained_at: BoundaryPoint,
    /// [β0_min, β0_max] of eq. (30); β0_max bounds the worst-case variance β0*
    /// of the robust H2 problem, eq. (14) (see [`EnvelopeBound::robust_sidak`]).
    pub beta0_range: (f64, f64),
    /// Sidak's bound eq. (19) with β0* replaced by its envelope bound β0_max.
    pub robust_sidak: f64,
    /// Panels of the frequency grid that was accepted (the c grid has one more point).
    pub panels: usize,
    /// Relative change of α_N^(2) from the grid with half as many panels.
    pub last_change: f64,
    /// The largest relative width (upper − attained)/upper of the φ2
    /// bracket at any frequency node: how far the envelope used may lie above
    /// the true φ2 (0 for one parameter, where φ2 is exact).
    pub envelope_bracket: f64,
    /// The accepted grid's boundary points, M⁻ and M⁺ at every c.
    pub boundary: Vec<BoundaryPoint>,
}

impl EnvelopeBound {
    /// The CSV header of [`EnvelopeBound::boundary_rows`].
    pub const BOUNDARY_HEADER: [&'static str; 4] = ["operator_minus1_or_plus1", "c", "beta0", "beta1"];

    /// The boundary points as CSV rows: -1 for M⁻ or +1 for M⁺, c, β0, β1.
    ///
    /// [ref: support]
    pub fn boundary_rows(&self) -> Vec<Vec<f64>> {
        self.boundary
            .iter()
            .map(|p| vec![if p.operator == BoundaryOperator::Lower { -1.0 } else { 1.0 }, p.c, p.beta0, p.beta1])
            .collect()
    }
}

/// The worst case over the Δ box bracketed by branch and bound.
#[derive(Debug, Clone, PartialEq)]
pub struct BranchAndBound {
    /// A rigorous lower bound on max_Δ P_N(Δ): the largest
    /// [`fdcert_gauss::union_lower_bound`] at the points evaluated.
    pub lower: f64,
    /// The Δ of the lower end.
    pub lower_delta: Vec<f64>,
    /// A rigorous upper bound on max_Δ P_N(Δ): the largest α_N^(2) over the
    /// cells that cover the box.
    pub upper: f64,
    /// The centre of the cell with the largest upper end.
    pub delta: Vec<f64>,
    /// Cells whose envelope bound was evaluated (the whole box included).
    pub cells: usize,
    /// Whether the upper end came within `worst_case_tol` of the lower end
    /// (otherwise `max_cells` ran out, or the worst cell shrank to a point,
    /// where the two bounds themselves differ by more).
    pub converged: bool,
}

/// The narrowest cell the branch and bound splits, relative to each parameter's range.
const MIN_CELL_WIDTH: f64 = 1e-6;

/// The most cells a branch and bound may be asked to evaluate.
pub const MAX_CELLS: usize = 100_000;

/// A rigorous lower bound on P_N(Δ) at one Δ: the first-exceedance or
/// Dawson–Sankoff bound from the residual's lags and their tail.
fn lower_at(sys: &UncertainSystem, delta: &[f64], test: Test) -> Result<f64, WorstCaseError> {
    let (beta, tail) = crate::residual::autocovariances_with_tail(&sys.at(delta)?, 3, test.frames)?;
    Ok(union_lower_bound(&beta, tail, test.threshold, test.frames)?)
}

/// The worst-case false alarm max_Δ P_N(Δ) over the box bracketed from both
/// sides: the box is split into cells, each with α_N^(2) of its own
/// sub-box as a rigorous upper bound on every Δ in it (the envelope of
/// [`envelope_bound`] over the cell, which shrinks toward the spectrum at a
/// point as the cell does), and each new cell's centre gives a rigorous lower
/// bound on the maximum; the cell with the largest upper end is halved along
/// its widest parameter (relative to its range) until that end is at most
/// (1 + `worst_case_tol`) times the best lower end, `max_cells` cells were
/// evaluated, or that cell is 1e-6 of every range wide (a point, for the bounds).  `start` (the gridded worst case) seeds the lower end and
/// `whole` is α_N^(2) of the whole box.
///
/// # Errors
/// Those of [`envelope_bound`] on a cell, and of the lower bound at a point.
///
/// [ref: beyond]
pub fn branch_and_bound(
    sys: &UncertainSystem,
    test: Test,
    options: &Options,
    start: &[f64],
    whole: f64,
) -> Result<BranchAndBound, WorstCaseError> {
    check_options(options)?;
    let ranges = sys.ranges().to_vec();
    let centre = |cell: &[(f64, f64)]| cell.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect::<Vec<f64>>();
    let (mut lower, mut lower_delta) = (lower_at(sys, start, test)?, start.to_vec());
    let root_centre = centre(&ranges);
    let at_centre = lower_at(sys, &root_centre, test)?;
    if at_centre > lower {
        (lower, lower_delta) = (at_centre, root_centre);
    }
    let mut cells: Vec<(Vec<(f64, f64)>, f64)> = vec![(ranges.clone(), whole)];
    let mut evaluated = 1;
    let bound_of = |cell: &[(f64, f64)]| -> Result<(f64, f64), WorstCaseError> {
        let sub = UncertainSystem::new(sys.m().clone(), cell)?;
        let upper = envelope_bound(&sub, test, options)?.alpha_n2;
        Ok((upper, lower_at(sys, &centre(cell), test)?))
    };
    let relative_width =
        |cell: &[(f64, f64)], i: usize| (cell[i].1 - cell[i].0) / (ranges[i].1 - ranges[i].0).max(f64::MIN_POSITIVE);
    loop {
        let top = cells.iter().enumerate().fold(0, |b, (i, c)| if c.1 > cells[b].1 { i } else { b });
        // A cell 1e-6 of the range wide is as good as its point: splitting it cannot tighten the upper end.
        let resolved = (0..ranges.len()).all(|i| relative_width(&cells[top].0, i) <= MIN_CELL_WIDTH);
        if cells[top].1 <= (1.0 + options.worst_case_tol) * lower || evaluated + 2 > options.max_cells || resolved {
            let converged = cells[top].1 <= (1.0 + options.worst_case_tol) * lower;
            return Ok(BranchAndBound {
                lower,
                lower_delta,
                upper: cells[top].1.max(lower),
                delta: centre(&cells[top].0),
                cells: evaluated,
                converged,
            });
        }
        let (cell, _) = cells.swap_remove(top);
        let axis = (0..cell.len())
            .max_by(|&a, &b| relative_width(&cell, a).total_cmp(&relative_width(&cell, b)))
            .expect("a parameter");
        let middle = 0.5 * (cell[axis].0 + cell[axis].1);
        let (mut left, mut right) = (cell.clone(), cell);
        left[axis].1 = middle;
        right[axis].0 = middle;
        let (a, b) = rayon::join(|| bound_of(&left), || bound_of(&right));
        for (half, result) in [(left, a?), (right, b?)] {
            let (upper, low) = result;
            if low > lower {
                (lower, lower_delta) = (low, centre(&half));
            }
            cells.push((half, upper));
        }
        evaluated += 2;
    }
}

/// The gridded worst case and the envelope bound.
#[derive(Debug, Clone, PartialEq)]
pub struct WorstCase {
    /// The bounds at every grid point.
    pub grid: Vec<BoundsAtDelta>,
    /// The Δ with the largest extended bound (refined when asked).
    pub worst: BoundsAtDelta,
    /// The envelope bound, for every number of uncertain parameters.
    pub envelope: EnvelopeBound,
    /// The worst case bracketed by branch and bound over the box.
    pub bracketed: BranchAndBound,
}

/// The most grid points per uncertain parameter.
pub const MAX_GRID_POINTS: usize = 100_000;

/// The smallest envelope tolerance accepted: the envelope integrals are
/// accurate to about 1e-12 relative, so a finer request cannot be met.
pub const MIN_ENVELOPE_TOL: f64 = 1e-10;

/// Checks the options against their documented ranges (the CLI flags and spec keys are these).
///
/// # Errors
/// [`WorstCaseError::InvalidOption`] naming the option.
///
/// [ref: support]
pub fn check_options(o: &Options) -> Result<(), WorstCaseError> {
    let bad = |name, value: f64, expected| Err(WorstCaseError::InvalidOption { name, value, expected });
    if !(2..=MAX_GRID_POINTS).contains(&o.grid_points) {
        return bad("grid_points", o.grid_points as f64, "in 2..=100000");
    }
    if !(o.envelope_tol >= MIN_ENVELOPE_TOL && o.envelope_tol < 1.0) {
        return bad("envelope_tol", o.envelope_tol, "in [1e-10, 1) (the envelope integrals' rounding is about 1e-12)");
    }
    if o.envelope_panels < 2 {
        return bad("envelope_panels", o.envelope_panels as f64, "at least 2");
    }
    if o.max_envelope_panels < o.envelope_panels {
        return bad("max_envelope_panels", o.max_envelope_panels as f64, "at least envelope_panels");
    }
    if !(o.worst_case_tol > 0.0 && o.worst_case_tol.is_finite()) {
        return bad("worst_case_tol", o.worst_case_tol, "positive and finite");
    }
    if !(1..=MAX_CELLS).contains(&o.max_cells) {
        return bad("max_cells", o.max_cells as f64, "in 1..=100000");
    }
    Ok(())
}

/// The grid of Δ: the product of `points` equally spaced values per parameter.
pub(crate) fn delta_grid(ranges: &[(f64, f64)], points: usize) -> Vec<Vec<f64>> {
    let axis = |&(lo, hi): &(f64, f64)| -> Vec<f64> {
        (0..points)
            .map(|i| if i + 1 == points { hi } else { (lo + (hi - lo) * i as f64 / (points - 1) as f64).min(hi) })
            .collect()
    };
    ranges.iter().map(axis).fold(vec![Vec::new()], |acc, ax| {
        acc.iter().flat_map(|p| ax.iter().map(move |&v| [p.as_slice(), &[v]].concat())).collect()
    })
}

/// Golden-section search for the largest extended bound along parameter
/// `i` in [lo, hi], the other parameters fixed.
fn refine_along(
    sys: &UncertainSystem,
    start: &BoundsAtDelta,
    i: usize,
    (lo, hi): (f64, f64),
    test: Test,
) -> Result<BoundsAtDelta, WorstCaseError> {
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let at = |x: f64| {
        let mut d = start.delta.clone();
        d[i] = x;
        bounds_at(sys, &d, test)
    };
    let (mut a, mut b) = (lo, hi);
    let (mut x1, mut x2) = (b - INV_PHI * (b - a), a + INV_PHI * (b - a));
    let (mut f1, mut f2) = (at(x1)?, at(x2)?);
    for _ in 0..60 {
        if (b - a) <= 1e-12 * (1.0 + a.abs().max(b.abs())) {
            break;
        }
        if f1.extended_sidak >= f2.extended_sidak {
            (b, x2, f2) = (x2, x1, f1);
            x1 = b - INV_PHI * (b - a);
            f1 = at(x1)?;
        } else {
            (a, x1, f1) = (x1, x2, f2);
            x2 = a + INV_PHI * (b - a);
            f2 = at(x2)?;
        }
    }
    let best = if f1.extended_sidak >= f2.extended_sidak { f1 } else { f2 };
    Ok(if best.extended_sidak > start.extended_sidak { best } else { start.clone() })
}

/// The worst case over the uncertainty set: the bounds on a grid of Δ, the
/// grid point with the largest extended bound refined between its
/// neighbours (one golden-section pass per parameter), and the envelope
/// bound α_N^(2).
///
/// The gridded worst case is a lower estimate of max_Δ of the extended bound;
/// α_N^(2) is an upper bound on P_N* (Lemmas 2-4), up to the frequency
/// quadrature, which is refined until α changes by less than
/// `options.envelope_tol`.
///
/// # Errors
/// Bad options, an unstable Δ ⋆ M anywhere on the grid, bound domain errors,
/// an envelope that does not settle within `max_envelope_panels`.
///
/// [ref: seed001 eqs. (17)-(20); seed001 Fig. 4]
pub fn worst_case(sys: &UncertainSystem, test: Test, options: &Options) -> Result<WorstCase, WorstCaseError> {
    worst_case_observed(sys, test, options, None)
}

/// A callback told (grid points done, grid points in all) as the grid is evaluated.
pub type GridProgress<'p> = Option<&'p (dyn Fn(usize, usize) + Sync)>;

/// [`worst_case`], reporting the grid's progress to `progress` (for a
/// progress bar).  The grid points are evaluated in parallel; the result
/// (an error too: the first failing point in grid order) is the same
/// whatever the thread count.
///
/// # Errors
/// As [`worst_case`].
///
/// [ref: seed001 eqs. (17)-(20); seed001 Fig. 4]
pub fn worst_case_observed(
    sys: &UncertainSystem,
    test: Test,
    options: &Options,
    progress: GridProgress<'_>,
) -> Result<WorstCase, WorstCaseError> {
    use rayon::prelude::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    check_options(options)?;
    let deltas = delta_grid(sys.ranges(), options.grid_points);
    let done = AtomicUsize::new(0);
    let grid = deltas
        .par_iter()
        .map(|d| {
            let b = bounds_at(sys, d, test);
            if let Some(report) = progress {
                report(done.fetch_add(1, Ordering::Relaxed) + 1, deltas.len());
            }
            b
        })
        .collect::<Vec<_>>()
        .into_iter()
        // The first failing point in grid order, whatever the threads did.
        .collect::<Result<Vec<_>, _>>()?;
    let best =
        grid.iter().enumerate().fold(0, |b, (i, g)| if g.extended_sidak > grid[b].extended_sidak { i } else { b });
    let mut worst = grid[best].clone();
    if options.refine {
        for (i, &(lo, hi)) in sys.ranges().iter().enumerate() {
            let step = (hi - lo) / (options.grid_points - 1) as f64;
            let x = worst.delta[i];
            worst = refine_along(sys, &worst, i, ((x - step).max(lo), (x + step).min(hi)), test)?;
        }
    }
    let envelope = envelope_bound(sys, test, options)?;
    let bracketed = branch_and_bound(sys, test, options, &worst.delta, envelope.alpha_n2)?;
    Ok(WorstCase { grid, worst, envelope, bracketed })
}

/// α_N^(2) on one frequency grid of `panels` panels: the largest extended
/// bound over the boundary points (`last_change` is left NaN).
fn envelope_on(sys: &UncertainSystem, panels: usize, test: Test) -> Result<EnvelopeBound, WorstCaseError> {
    let env = sys.spectral_envelope(panels)?;
    let boundary = env.boundary();
    let mut best: Option<(f64, BoundaryPoint)> = None;
    for p in &boundary {
        let b = extended_sidak_bound(p.beta0, p.beta1, test.threshold, test.frames)?;
        if best.is_none_or(|(v, _)| b > v) {
            best = Some((b, *p));
        }
    }
    let (alpha_n2, attained_at) = best.expect("a grid has boundary points");
    let beta0_range = env.beta0_range();
    let robust_sidak = sidak_bound(prob_outside(test.threshold, 0.0, beta0_range.1.sqrt()), test.frames)?;
    let envelope_bracket = env
        .nodes
        .iter()
        .map(|r| if r.upper > 0.0 { (r.upper - r.upper_attained) / r.upper } else { 0.0 })
        .fold(0.0, f64::max);
    Ok(EnvelopeBound {
        alpha_n2,
        attained_at,
        beta0_range,
        robust_sidak,
        panels,
        last_change: f64::NAN,
        envelope_bracket,
        boundary,
    })
}

/// The spectral-envelope bound α_N^(2) (seed 001 Sec. IV-B, Lemmas 2-4):
/// φ1, φ2 at each frequency (exact for one uncertain parameter; for several,
/// the verified bounds of [`UncertainSystem::spectrum_range`], which only
/// enlarge Υ̃1, so α_N^(2) stays an upper bound), the boundary of Υ̃1 traced
/// by M⁻ and M⁺ on the panel ends, the grid doubled until α changes by less
/// than the tolerance.
///
/// # Errors
/// Those of [`worst_case`].
///
/// [ref: seed001 Sec. IV-B]
pub fn envelope_bound(sys: &UncertainSystem, test: Test, options: &Options) -> Result<EnvelopeBound, WorstCaseError> {
    check_options(options)?;
    let mut last = envelope_on(sys, options.envelope_panels, test)?;
    while last.panels * 2 <= options.max_envelope_panels {
        let mut next = envelope_on(sys, last.panels * 2, test)?;
        let diff = (next.alpha_n2 - last.alpha_n2).abs();
        next.last_change = if next.alpha_n2 > 0.0 { diff / next.alpha_n2 } else { diff };
        if next.last_change <= options.envelope_tol {
            return Ok(next);
        }
        last = next;
    }
    Err(WorstCaseError::NotConverged { change: last.last_change, panels: last.panels, tol: options.envelope_tol })
}

impl WorstCase {
    /// The CSV header of [`WorstCase::grid_rows`]: `delta` (or `delta1`, `delta2`, …), then the statistics.
    ///
    /// [ref: support]
    pub fn grid_header(&self) -> Vec<String> {
        let k = self.worst.delta.len();
        let mut header: Vec<String> =
            (0..k).map(|i| if k == 1 { "delta".into() } else { format!("delta{}", i + 1) }).collect();
        header.extend(["beta0", "beta1", "beta2", "p1", "sidak", "extended_sidak"].map(String::from));
        header
    }

    /// The grid as CSV rows: delta (each parameter), beta0, beta1, beta2, p1, sidak, extended_sidak.
    ///
    /// [ref: support]
    pub fn grid_rows(&self) -> Vec<Vec<f64>> {
        self.grid
            .iter()
            .map(|g| {
                let mut r = g.delta.clone();
                r.extend([g.beta0, g.beta1, g.beta2, g.p1, g.sidak, g.extended_sidak]);
                r
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fdcert_linsys::StateSpace;
    use fdcert_linsys::faer::mat;

    #[test]
    fn grid_covers_the_corners() {
        let g = delta_grid(&[(-1.0, 1.0), (0.0, 2.0)], 3);
        assert_eq!(g.len(), 9);
        assert_eq!(g[0], vec![-1.0, 0.0]);
        assert_eq!(g[8], vec![1.0, 2.0]);
    }

    /// x⁺ = 0.9 x + 0.1 w_δ + n, z = x, r = x: one uncertainty channel, one noise input.
    fn first_order(range: (f64, f64)) -> UncertainSystem {
        let m = StateSpace::new(
            mat![[0.9]].as_ref(),
            mat![[0.1, 1.0]].as_ref(),
            mat![[1.0], [1.0]].as_ref(),
            mat![[0.0, 0.0], [0.0, 0.0]].as_ref(),
            0.01,
        )
        .unwrap();
        UncertainSystem::new(m, &[range]).unwrap()
    }

    #[test]
    fn bad_options_are_named() {
        let sys = first_order((-1.0, 1.0));
        let test = Test { threshold: 10.0, frames: 1000 };
        let o = Options { grid_points: 1, ..Options::default() };
        let e = worst_case(&sys, test, &o).unwrap_err();
        assert!(e.to_string().contains("grid_points = 1"), "{e}");
        let o = Options { envelope_tol: 0.0, ..Options::default() };
        assert!(matches!(worst_case(&sys, test, &o), Err(WorstCaseError::InvalidOption { name: "envelope_tol", .. })));
    }

    #[test]
    fn the_observed_grid_reports_every_point_and_changes_nothing() {
        let sys = first_order((-0.5, 0.5));
        let test = Test { threshold: 10.0, frames: 1000 };
        let o = Options { grid_points: 37, ..Options::default() };
        let calls = std::sync::Mutex::new(Vec::new());
        let report = |done: usize, total: usize| calls.lock().unwrap().push((done, total));
        let observed = worst_case_observed(&sys, test, &o, Some(&report)).unwrap();
        let mut calls = calls.into_inner().unwrap();
        calls.sort_unstable();
        assert_eq!(calls, (1..=37).map(|d| (d, 37)).collect::<Vec<_>>());
        assert_eq!(format!("{observed:?}"), format!("{:?}", worst_case(&sys, test, &o).unwrap()));
    }
}
