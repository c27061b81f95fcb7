//! Verified extremes of the residual spectrum Φ_R(ω, Δ) = ‖T(Δ)‖² over a box
//! of several real uncertain parameters, at one frequency, by branch and
//! bound.  T(Δ) = M22 + M21 Δ (I − M11 Δ)⁻¹ M12 is the residual row of
//! Δ ⋆ M at e^{jω} (seed 001 eq. (3)).
//!
//! # The bound on a sub-box
//! Let Δc be the sub-box's centre, R = diag(r) its half widths, E = Δ − Δc
//! = R S with |S| ≤ I.  With the one LU of A = I − M11 Δc,
//! v = A⁻¹ M12, G = A⁻¹ M11 (= M11 (I − Δc M11)⁻¹), w = M21 (I + Δc G)
//! (= M21 (I − Δc M11)⁻¹), the identities
//! (I − Δ M11)⁻¹ = (I − Δc M11)⁻¹ (I − E G)⁻¹ and (I − EG)⁻¹ = I + (I − EG)⁻¹ E G give
//!
//! T(Δ) = T(Δc) + Σ_i e_i w_i v_i + ρ(Δ),  ρ(Δ) = w R (I − S G R)⁻¹ S (G R) S v,
//!
//! so that, where ‖GR‖_F < 1, ‖ρ(Δ)‖ ≤ ρ̄ = ‖wR‖₂ ‖GR‖_F ‖v‖_F / (1 − ‖GR‖_F),
//! which is second order in the box size.  The linear part's norm is convex in
//! e, so its largest value over the box is at a vertex (enumerated for up to
//! [`MAX_VERTEX_PARAMETERS`] parameters, bounded by the triangle inequality
//! beyond) and its smallest is bounded below by the tangent plane at an
//! approximate minimiser (coordinate descent): Φ over the sub-box lies in
//! [(ℓ − ρ̄)₊², (u + ρ̄)²] for the linear part's bounds ℓ, u.  The search
//! splits the sub-box with the largest (smallest) bound until the bound is
//! within the gap of the best value Φ takes at a point evaluated.  It splits
//! along the parameter where halving r_i lowers ρ̄ most (largest r_i ∂ρ̄/∂r_i),
//! because the gap between a cell's bound and its vertex values is the
//! remainder's; cells without a remainder split along the largest ‖a_i‖ r_i.  Each bound is widened by
//! 64(k + m) unit roundoffs of its size for the rounding of this algebra;
//! the rounding of M's frequency response itself is that of
//! [`crate::frequency_response`].

use crate::error::LinsysError;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use std::collections::BinaryHeap;

/// Up to this many parameters the linear part's maximum is found at the
/// vertices (2^k of them); beyond, it is bounded by the triangle inequality.
pub const MAX_VERTEX_PARAMETERS: usize = 8;

/// The smallest and largest Φ over the box, each bracketed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Extremes {
    /// A lower bound on min Φ.
    pub lower: f64,
    /// The smallest Φ found at a point, and the point.
    pub lower_attained: (f64, Vec<f64>),
    /// An upper bound on max Φ.
    pub upper: f64,
    /// The largest Φ found at a point, and the point.
    pub upper_attained: (f64, Vec<f64>),
}

/// M's frequency response at one ω, partitioned by the k uncertainty channels.
pub(crate) struct Partitioned {
    m11: Mat<c64>,
    m12: Mat<c64>,
    m21: Mat<c64>,
    m22: Mat<c64>,
}

/// What one sub-box's centre gives.
struct Local {
    /// T(Δc), 1 × m.
    t: Mat<c64>,
    /// a_i = w_i v_i, the linear coefficients (k rows of 1 × m).
    a: Mat<c64>,
    /// ρ̄, the bound on the remainder.
    remainder: f64,
    /// The axis to split.
    axis: usize,
}

/// A sub-box in the search, ordered by its bound.
struct Cell {
    key: f64,
    center: Vec<f64>,
    half: Vec<f64>,
    axis: usize,
}

impl PartialEq for Cell {
    fn eq(&self, other: &Self) -> bool {
        self.key.total_cmp(&other.key).is_eq()
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Cell {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.key.total_cmp(&other.key)
    }
}

/// ‖row‖² of a 1 × m complex matrix (or any matrix: the squared Frobenius norm).
fn norm_sqr(m: &Mat<c64>) -> f64 {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)].norm_sqr()).sum::<f64>()).sum()
}

impl Partitioned {
    /// Splits T = [[M11, M12], [M21, M22]] after the first k rows and columns.
    pub(crate) fn new(t: &Mat<c64>, k: usize) -> Self {
        let (p, q) = (t.nrows(), t.ncols());
        Partitioned {
            m11: Mat::from_fn(k, k, |i, j| t[(i, j)]),
            m12: Mat::from_fn(k, q - k, |i, j| t[(i, k + j)]),
            m21: Mat::from_fn(p - k, k, |i, j| t[(k + i, j)]),
            m22: Mat::from_fn(p - k, q - k, |i, j| t[(k + i, k + j)]),
        }
    }

    fn k(&self) -> usize {
        self.m11.nrows()
    }

    /// T(Δ) at a point, or `None` where I − M11 Δ is singular.
    fn value(&self, delta: &[f64]) -> Option<f64> {
        self.local(delta, &vec![0.0; delta.len()]).map(|l| norm_sqr(&l.t))
    }

    /// The expansion about the centre of a sub-box, or `None` where the
    /// remainder cannot be bounded (‖GR‖_F ≥ 1 or a singular A).
    fn local(&self, center: &[f64], half: &[f64]) -> Option<Local> {
        let k = self.k();
        let a = Mat::from_fn(k, k, |i, j| {
            let one = if i == j { c64::new(1.0, 0.0) } else { c64::new(0.0, 0.0) };
            one - self.m11[(i, j)] * center[j]
        });
        let lu = a.partial_piv_lu();
        let v = lu.solve(&self.m12);
        let g = lu.solve(&self.m11);
        // w = M21 (I + Δc G)
        let w = Mat::from_fn(1, k, |_, j| {
            self.m21[(0, j)] + (0..k).map(|i| self.m21[(0, i)] * center[i] * g[(i, j)]).sum::<c64>()
        });
        let m = self.m12.ncols();
        let t = Mat::from_fn(1, m, |_, j| {
            self.m22[(0, j)] + (0..k).map(|i| self.m21[(0, i)] * center[i] * v[(i, j)]).sum::<c64>()
        });
        let gr: f64 = (0..k).map(|i| (0..k).map(|j| (g[(i, j)] * half[j]).norm_sqr()).sum::<f64>()).sum::<f64>().sqrt();
        let wr: f64 = (0..k).map(|i| (w[(0, i)] * half[i]).norm_sqr()).sum::<f64>().sqrt();
        let v_norm = norm_sqr(&v).sqrt();
        if !(gr < 1.0 && wr.is_finite() && v_norm.is_finite() && norm_sqr(&t).is_finite()) {
            return None;
        }
        let remainder = if gr == 0.0 { 0.0 } else { wr * gr * v_norm / (1.0 - gr) };
        let a = Mat::from_fn(k, m, |i, j| w[(0, i)] * v[(i, j)]);
        // The gap between the bound and the best value is the remainder's:
        // split where halving r_i lowers ρ̄ most, r_i ∂ρ̄/∂r_i (the linear
        // coefficients' spread ‖a_i‖ r_i where there is no remainder).
        let score = |i: usize| {
            if remainder == 0.0 || wr == 0.0 {
                return (0..m).map(|j| a[(i, j)].norm_sqr()).sum::<f64>().sqrt() * half[i];
            }
            let w_i = (w[(0, i)] * half[i]).norm_sqr();
            let g_i: f64 = (0..k).map(|r| (g[(r, i)] * half[i]).norm_sqr()).sum();
            v_norm * (w_i / wr * gr / (1.0 - gr) + wr * g_i / gr / (1.0 - gr).powi(2))
        };
        let axis = (0..k).fold(0, |best, i| if score(i) > score(best) { i } else { best });
        Some(Local { t, a, remainder, axis })
    }

    /// ‖T(Δc) + Σ e_i a_i‖ at a real e.
    fn linear_norm(local: &Local, e: &[f64]) -> f64 {
        let m = local.t.ncols();
        (0..m)
            .map(|j| (local.t[(0, j)] + (0..e.len()).map(|i| local.a[(i, j)] * e[i]).sum::<c64>()).norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// The largest linear-part norm over the box and the vertex offset that gives it.
    fn linear_max(local: &Local, half: &[f64]) -> (f64, Vec<f64>) {
        let k = half.len();
        if k > MAX_VERTEX_PARAMETERS {
            let m = local.t.ncols();
            let bound = norm_sqr(&local.t).sqrt()
                + (0..k).map(|i| half[i] * (0..m).map(|j| local.a[(i, j)].norm_sqr()).sum::<f64>().sqrt()).sum::<f64>();
            return (bound, vec![0.0; k]);
        }
        (0..1usize << k)
            .map(|bits| {
                let e: Vec<f64> = (0..k).map(|i| if bits >> i & 1 == 1 { half[i] } else { -half[i] }).collect();
                (Self::linear_norm(local, &e), e)
            })
            .fold((f64::NEG_INFINITY, Vec::new()), |best, x| if x.0 > best.0 { x } else { best })
    }

    /// A lower bound on the smallest linear-part norm over the box, and the
    /// offset that approximately attains it: coordinate descent on the convex
    /// f(e) = ‖T + Σ e_i a_i‖², then f(e*) + min over the box of ∇f(e*)·(e − e*).
    fn linear_min(local: &Local, half: &[f64]) -> (f64, Vec<f64>) {
        let (k, m) = (half.len(), local.t.ncols());
        let mut e = vec![0.0; k];
        let residual = |e: &[f64]| -> Vec<c64> {
            (0..m).map(|j| local.t[(0, j)] + (0..k).map(|i| local.a[(i, j)] * e[i]).sum::<c64>()).collect()
        };
        for _ in 0..16 {
            for i in 0..k {
                let r = residual(&e);
                let aa: f64 = (0..m).map(|j| local.a[(i, j)].norm_sqr()).sum();
                if aa > 0.0 {
                    let ra: f64 = (0..m).map(|j| (r[j] * local.a[(i, j)].conj()).re).sum();
                    e[i] = (e[i] - ra / aa).clamp(-half[i], half[i]);
                }
            }
        }
        let r = residual(&e);
        let f: f64 = r.iter().map(|z| z.norm_sqr()).sum();
        let slope: f64 = (0..k)
            .map(|i| {
                let g = 2.0 * (0..m).map(|j| (r[j] * local.a[(i, j)].conj()).re).sum::<f64>();
                (g * (-half[i] - e[i])).min(g * (half[i] - e[i]))
            })
            .sum();
        ((f + slope).max(0.0).sqrt(), e)
    }
}

/// Which extreme a search is for.
#[derive(Clone, Copy, PartialEq)]
enum Extreme {
    Max,
    Min,
}

/// One branch-and-bound search: the cells by bound (the key is the upper
/// bound for the maximum, minus the lower bound for the minimum, so the
/// heap's top is always the weakest cell) and the best value found.
struct Search<'s> {
    sys: &'s Partitioned,
    extreme: Extreme,
    ranges: &'s [(f64, f64)],
    full_half: Vec<f64>,
    slack: f64,
    heap: BinaryHeap<Cell>,
    best: (f64, Vec<f64>),
}

impl Search<'_> {
    /// Bounds Φ on a sub-box, updates the best point, and queues the cell.
    fn push(&mut self, center: Vec<f64>, half: Vec<f64>) -> Result<(), LinsysError> {
        let Some(local) = self.sys.local(&center, &half) else {
            if half.iter().zip(&self.full_half).all(|(&a, &b)| a <= 1e-12 * b) {
                return Err(ill_posed(f64::NAN));
            }
            // Unbounded here: split along the widest axis relative to the box.
            let axis = (0..half.len())
                .fold(0, |b, i| if half[i] * self.full_half[b] > half[b] * self.full_half[i] { i } else { b });
            self.heap.push(Cell { key: f64::INFINITY, center, half, axis });
            return Ok(());
        };
        let (bound, offset) = match self.extreme {
            Extreme::Max => Partitioned::linear_max(&local, &half),
            Extreme::Min => Partitioned::linear_min(&local, &half),
        };
        // Points reported as attained are kept inside the box against rounding.
        let inside =
            |p: Vec<f64>| -> Vec<f64> { p.iter().zip(self.ranges).map(|(x, &(lo, hi))| x.clamp(lo, hi)).collect() };
        let point = inside(center.iter().zip(&offset).map(|(x, d)| x + d).collect());
        let extreme = self.extreme;
        let better = |v: f64, best: f64| if extreme == Extreme::Max { v > best } else { v < best };
        // T at the centre is the expansion's own T(Δc): no second solve for it.
        let middle = inside(center.clone());
        for (value, at) in [(Some(norm_sqr(&local.t)), middle), (self.sys.value(&point), point)] {
            if let Some(value) = value
                && better(value, self.best.0)
            {
                self.best = (value, at);
            }
        }
        let key = match self.extreme {
            Extreme::Max => (bound + local.remainder).powi(2) * (1.0 + self.slack),
            Extreme::Min => -((bound - local.remainder).max(0.0).powi(2) * (1.0 - self.slack)),
        };
        self.heap.push(Cell { key, center, half, axis: local.axis });
        Ok(())
    }

    /// Splits the weakest cell until `settled(bound, best)` or `max_cells`
    /// cells have been split; returns the bound (the weakest cell's).
    fn run(&mut self, max_cells: usize, settled: impl Fn(f64, f64) -> bool) -> Result<f64, LinsysError> {
        for _ in 0..max_cells {
            let top = self.heap.peek().expect("a search keeps at least one cell");
            let bound = if self.extreme == Extreme::Max { top.key } else { -top.key };
            if settled(bound, self.best.0) {
                break;
            }
            let cell = self.heap.pop().expect("peeked");
            for (center, half) in split(&cell.center, &cell.half, cell.axis) {
                self.push(center, half)?;
            }
        }
        let top = self.heap.peek().expect("a search keeps at least one cell").key;
        Ok(if self.extreme == Extreme::Max { top } else { -top })
    }
}

fn ill_posed(rcond: f64) -> LinsysError {
    LinsysError::IllPosed { what: "Δ ⋆ M on the uncertainty box", loop_gain: "M11 Δ", rcond }
}

/// The verified range of Φ over the box `ranges` at one frequency, to the
/// relative `gap` (of the largest value, for the minimum too), splitting at
/// most `max_cells` sub-boxes per extreme (beyond, the bounds are returned
/// as they stand: still bounds, only wider than the gap).
///
/// # Errors
/// [`LinsysError::IllPosed`] if I − M11 Δ is singular at the box's centre,
/// or the remainder cannot be bounded on sub-boxes 1e-12 of the range.
pub(crate) fn extremes(
    sys: &Partitioned,
    ranges: &[(f64, f64)],
    gap: f64,
    max_cells: usize,
) -> Result<Extremes, LinsysError> {
    let center: Vec<f64> = ranges.iter().map(|&(lo, hi)| 0.5 * (lo + hi)).collect();
    let half: Vec<f64> = ranges.iter().map(|&(lo, hi)| 0.5 * (hi - lo)).collect();
    let at_center = sys.value(&center).ok_or_else(|| ill_posed(0.0))?;
    let slack = 64.0 * (sys.k() + sys.m12.ncols()) as f64 * f64::EPSILON;
    let mut searches = [Extreme::Max, Extreme::Min].map(|extreme| Search {
        sys,
        extreme,
        ranges,
        full_half: half.clone(),
        slack,
        heap: BinaryHeap::new(),
        best: (at_center, center.clone()),
    });
    let [max, min] = &mut searches;
    max.push(center.clone(), half.clone())?;
    let upper = max.run(max_cells, |bound, best| bound <= best * (1.0 + gap))?;
    let floor = gap * max.best.0;
    min.push(center, half)?;
    let lower = min.run(max_cells, |bound, best| bound >= best - floor)?;
    let [max, min] = searches;
    Ok(Extremes { lower, lower_attained: min.best, upper, upper_attained: max.best })
}

/// The two halves of a sub-box along `axis`.
fn split(center: &[f64], half: &[f64], axis: usize) -> [(Vec<f64>, Vec<f64>); 2] {
    let mut h = half.to_vec();
    h[axis] *= 0.5;
    let (mut lo, mut hi) = (center.to_vec(), center.to_vec());
    lo[axis] -= h[axis];
    hi[axis] += h[axis];
    [(lo, h.clone()), (hi, h)]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random partitioned response with k channels and m noise inputs
    /// (entries from a fixed linear congruential stream).
    fn response(k: usize, m: usize, seed: u64) -> Partitioned {
        let mut state = seed;
        let mut next = || {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let t = Mat::from_fn(k + 1, k + m, |i, j| {
            let scale = if i < k && j < k { 0.6 } else { 1.0 };
            c64::new(scale * next(), scale * next())
        });
        Partitioned::new(&t, k)
    }

    /// The bound on one large sub-box holds at every sampled point of it: the
    /// remainder term is what makes it a bound (without it, this fails).
    #[test]
    fn one_cell_bound_holds_on_its_whole_box() {
        for seed in 0..200u64 {
            let k = 2 + (seed % 2) as usize;
            let sys = response(k, 1 + (seed % 3) as usize, seed);
            let center: Vec<f64> = (0..k).map(|i| 0.1 * (i as f64) - 0.05).collect();
            let half: Vec<f64> = (0..k).map(|i| 0.2 + 0.1 * ((seed as usize + i) % 3) as f64).collect();
            let Some(local) = sys.local(&center, &half) else { continue };
            let (u, _) = Partitioned::linear_max(&local, &half);
            let (l, _) = Partitioned::linear_min(&local, &half);
            let (lower, upper) = ((l - local.remainder).max(0.0).powi(2), (u + local.remainder).powi(2));
            let steps = 9usize;
            for idx in 0..steps.pow(k as u32) {
                let d: Vec<f64> = (0..k)
                    .map(|i| {
                        let s = (idx / steps.pow(i as u32)) % steps;
                        center[i] + half[i] * (2.0 * s as f64 / (steps - 1) as f64 - 1.0)
                    })
                    .collect();
                let Some(v) = sys.value(&d) else { continue };
                assert!(
                    v <= upper * (1.0 + 1e-12) && v >= lower * (1.0 - 1e-12),
                    "seed {seed}, Δ {d:?}: {v} ∉ [{lower}, {upper}]"
                );
            }
        }
    }
}
