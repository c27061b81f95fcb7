//! The missed detection bounded over every value of one real uncertain
//! parameter δ in its range, not only on a grid.
//!
//! # Derivation (docs/certify.md, "missed detection over Δ")
//! With one uncertainty channel, w_Δ = δ z closes M through the scalar
//! g(δ) = δ / (1 - D11 δ), increasing in δ wherever the loop is well posed,
//! and the closed loop is affine in g:
//! `A(g) = A + g B1 C1`, `b(g) = b_f + g B1 D1f`, `c(g) = C2 + g D21 C1`,
//! `d(g) = D2f + g D21 D1f` (B1, C1, D11, D21, D1f the Δ channel's rows and
//! columns of M, b_f, D2f the fault column).  On a cell [δa, δb] the fault
//! response μ_i(δ) of the N0 faulty frames therefore lies in intervals
//! computed by interval arithmetic with outward rounding from g ∈ [g(δa), g(δb)].
//! The half-space bound of [`crate::halfspace_miss_bound`] holds for every
//! direction v; for all δ in the cell at once it becomes
//! `M(k) <= Φ̄(c_low(v) / σ⁺(v))` with
//! `c_low(v) = Σ_i min over μ_i of min(v_i(-H - μ_i), v_i(H - μ_i))` (the
//! worse end of each interval) and `σ⁺(v)² = Σ_l c_l Γ_l`, where
//! Γ_l = (1/π) ∫ φ2(ω) cos(lω) dω are the cosine moments of the spectral
//! envelope's upper edge φ2 = max_δ Φ_R(ω, δ): since |V(e^{jω})|² >= 0,
//! vᵀΣ(δ)v <= σ⁺(v)² for every δ in the range.  The quadrature of Γ_l is done
//! on two nested frequency grids and their difference added.  The largest
//! cell bound is a bound on max_δ max_k M(k); v is taken from the dominating
//! points at the cell's grid ends, which affects tightness only.

use crate::error::{CertifyError, require};
use crate::metrics::PointData;
use crate::miss_bound::{MissBound, cholesky, cholesky_solve, toeplitz};
use crate::residual::ResidualModel;
use fdcert_gauss::norm_sf;
use fdcert_linsys::FaultSignal;

/// Cells per interval between two grid points.
const CELLS_PER_GRID_STEP: usize = 4;

/// An interval with outward rounding.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Interval {
    lo: f64,
    hi: f64,
}

impl Interval {
    fn point(x: f64) -> Interval {
        Interval { lo: x, hi: x }
    }

    /// Widened by one relative ulp and the smallest normal, so every rounded
    /// operation's interval contains the exact result.
    fn outward(lo: f64, hi: f64) -> Interval {
        Interval {
            lo: lo - (lo.abs() * f64::EPSILON + f64::MIN_POSITIVE),
            hi: hi + (hi.abs() * f64::EPSILON + f64::MIN_POSITIVE),
        }
    }

    fn add(self, o: Interval) -> Interval {
        Interval::outward(self.lo + o.lo, self.hi + o.hi)
    }

    fn mul(self, o: Interval) -> Interval {
        let p = [self.lo * o.lo, self.lo * o.hi, self.hi * o.lo, self.hi * o.hi];
        Interval::outward(
            p.iter().copied().fold(f64::INFINITY, f64::min),
            p.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        )
    }

    /// a + g b for point a, b and interval g.
    fn affine(a: f64, b: f64, g: Interval) -> Interval {
        Interval::point(a).add(Interval::point(b).mul(g))
    }
}

/// The fault-mean intervals of one cell of δ.
#[derive(Debug, Clone, PartialEq)]
struct Cell {
    delta: (f64, f64),
    /// Index of the grid interval the cell lies in (its ends' dominating points give v).
    grid_step: usize,
    means: Vec<Interval>,
}

/// The precomputed pieces of the bound over the range.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RobustMiss {
    cells: Vec<Cell>,
    /// Γ_l on two nested grids.
    gamma: [Vec<f64>; 2],
}

/// The result at one threshold.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RobustMissBound {
    pub value: f64,
    /// The δ cell where it is attained.
    pub cell: (f64, f64),
}

impl RobustMiss {
    /// Fault-mean intervals on the cells between consecutive `grid` values of
    /// the single parameter, and the envelope's cosine moments.
    ///
    /// # Errors
    /// More than one parameter, envelope errors.
    pub(crate) fn new(
        model: &ResidualModel,
        fault: &FaultSignal,
        n0: usize,
        grid: &[f64],
    ) -> Result<Self, CertifyError> {
        require(model.ranges().len() == 1, "uncertain parameters", model.ranges().len() as f64, "exactly one")?;
        let m = model.m();
        let (a, b, c, d) = (m.a(), m.b(), m.c(), m.d());
        let n = m.n_states();
        let f_col = m.n_inputs() - 1;
        let d11 = d[(0, 0)];
        // The loop is well posed on the whole range (checked by the model's UncertainSystem), so
        // 1 - D11 δ keeps one sign there and g is increasing on every cell.
        let g_of = |delta: f64| delta / (1.0 - d11 * delta);
        let mut cells = Vec::new();
        for (step, w) in grid.windows(2).enumerate() {
            for s in 0..CELLS_PER_GRID_STEP {
                let lo = w[0] + (w[1] - w[0]) * s as f64 / CELLS_PER_GRID_STEP as f64;
                let hi = if s + 1 == CELLS_PER_GRID_STEP {
                    w[1]
                } else {
                    w[0] + (w[1] - w[0]) * (s + 1) as f64 / CELLS_PER_GRID_STEP as f64
                };
                let (ga, gb) = (g_of(lo), g_of(hi));
                let g = Interval::outward(ga.min(gb), ga.max(gb));
                // The closed loop's entries as intervals.
                let a_g: Vec<Vec<Interval>> = (0..n)
                    .map(|i| (0..n).map(|j| Interval::affine(a[(i, j)], b[(i, 0)] * c[(0, j)], g)).collect())
                    .collect();
                let b_g: Vec<Interval> =
                    (0..n).map(|i| Interval::affine(b[(i, f_col)], b[(i, 0)] * d[(0, f_col)], g)).collect();
                let c_g: Vec<Interval> =
                    (0..n).map(|j| Interval::affine(c[(1, j)], d[(1, 0)] * c[(0, j)], g)).collect();
                let d_g = Interval::affine(d[(1, f_col)], d[(1, 0)] * d[(0, f_col)], g);
                let mut x = vec![Interval::point(0.0); n];
                let mut means = Vec::with_capacity(n0);
                for i in 0..n0 {
                    let f = Interval::point(fault.component(i, 0));
                    let mu = (0..n).fold(d_g.mul(f), |acc, j| acc.add(c_g[j].mul(x[j])));
                    means.push(mu);
                    x = (0..n).map(|r| (0..n).fold(b_g[r].mul(f), |acc, j| acc.add(a_g[r][j].mul(x[j])))).collect();
                }
                if means.iter().any(|m| !(m.lo.is_finite() && m.hi.is_finite())) {
                    return Err(CertifyError::InvalidParameter {
                        name: "fault response interval",
                        value: f64::INFINITY,
                        expected: "finite (the interval recursion overflowed; use more grid points)",
                    });
                }
                cells.push(Cell { delta: (lo, hi), grid_step: step, means });
            }
        }
        let sys = model.uncertain_noise().expect("one uncertain parameter");
        let panels = (8 * n0).max(256);
        let gamma = [
            sys.spectral_envelope(panels)?.upper_autocovariances(n0),
            sys.spectral_envelope(2 * panels)?.upper_autocovariances(n0),
        ];
        Ok(RobustMiss { cells, gamma })
    }

    /// σ⁺(v)² = Σ_l c_l Γ_l, the larger of the two grids plus their difference.
    fn variance_bound(&self, v: &[f64]) -> f64 {
        let n0 = v.len();
        let c: Vec<f64> = (0..n0)
            .map(|l| {
                let s: f64 = (0..n0 - l).map(|i| v[i] * v[i + l]).sum();
                if l == 0 { s } else { 2.0 * s }
            })
            .collect();
        let size: f64 = (0..n0).map(|l| (c[l] * self.gamma[1][l]).abs()).sum();
        let [s1, s2] = [&self.gamma[0], &self.gamma[1]].map(|g| (0..n0).map(|l| c[l] * g[l]).sum::<f64>());
        s1.max(s2) + (s1 - s2).abs() + 4.0 * n0 as f64 * f64::EPSILON * size
    }

    /// The bound over the whole range at threshold H, from the grid points'
    /// statistics and their half-space bounds (whose dominating points give v).
    pub(crate) fn bound(&self, grid: &[PointData], bounds: &[MissBound], threshold: f64) -> RobustMissBound {
        let directions: Vec<Vec<f64>> = grid
            .iter()
            .zip(bounds)
            .map(|(p, b)| {
                let n0 = p.means.len();
                // v = Σ⁻¹ x*, the normal of the supporting half-space at the dominating point.
                cholesky(&toeplitz(&p.beta, n0)).map_or(vec![0.0; n0], |l| cholesky_solve(&l, &b.dominating_point))
            })
            .collect();
        let mut worst = RobustMissBound { value: 0.0, cell: self.cells[0].delta };
        for cell in &self.cells {
            let mut best = 1.0f64;
            for v in [&directions[cell.grid_step], &directions[cell.grid_step + 1]] {
                if v.iter().all(|&x| x == 0.0) {
                    continue;
                }
                let eps = 4.0 * v.len() as f64 * f64::EPSILON;
                let (mut c_low, mut size) = (0.0, 0.0);
                for (vi, mu) in v.iter().zip(&cell.means) {
                    // min over μ ∈ [lo, hi] and the box side of v_i x_i, x_i ∈ [-H - μ, H - μ].
                    let term = if *vi >= 0.0 { vi * (-threshold - mu.hi) } else { vi * (threshold - mu.lo) };
                    c_low += term;
                    size += term.abs();
                }
                let c_low = c_low - eps * size;
                let sd = self.variance_bound(v).sqrt() * (1.0 + f64::EPSILON);
                if c_low > 0.0 && sd > 0.0 {
                    best = best.min(norm_sf(c_low / sd));
                }
            }
            if best > worst.value {
                worst = RobustMissBound { value: best, cell: cell.delta };
            }
        }
        worst
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fdcert_linsys::StateSpace;
    use fdcert_linsys::faer::mat;

    /// x⁺ = 0.5 x + w_Δ + n + f, z = x, r = x: the loop x⁺ = (0.5 + δ) x + n + f.
    fn model() -> ResidualModel {
        let m = StateSpace::new(
            mat![[0.5]].as_ref(),
            mat![[1.0, 1.0, 1.0]].as_ref(),
            mat![[1.0], [1.0]].as_ref(),
            mat![[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]].as_ref(),
            1.0,
        )
        .unwrap();
        ResidualModel::new(m, &[(-0.2, 0.3)]).unwrap()
    }

    #[test]
    fn cell_intervals_contain_the_fault_response_at_every_sampled_delta() {
        let model = model();
        let fault = FaultSignal::Bias(vec![2.0]);
        let grid: Vec<f64> = (0..=10).map(|i| -0.2 + 0.05 * f64::from(i)).collect();
        let rm = RobustMiss::new(&model, &fault, 6, &grid).unwrap();
        for cell in &rm.cells {
            for s in 0..=8 {
                let d = cell.delta.0 + (cell.delta.1 - cell.delta.0) * f64::from(s) / 8.0;
                let mu = model.at(&[d]).unwrap().fault_means(&fault, 6).unwrap();
                for (m, iv) in mu.iter().zip(&cell.means) {
                    assert!(iv.lo <= *m && *m <= iv.hi, "δ = {d}: {m} outside [{}, {}]", iv.lo, iv.hi);
                }
            }
        }
    }
}
