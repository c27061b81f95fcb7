//! The exact expectation of the null-space C₀ = E[M̄_p M̄_pᵀ] of any order p
//! under the Gaussian perturbation of seed 003 eq. (C-2) (the limit L → ∞ of
//! eq. (C-4b)), where A = Ā + ΔA ∘ Z_A and B, C, D likewise, all entries of
//! the Z independent standard normals.
//!
//! M̄_p = [[M_p, N_p], [0, I]] (eq. (4-7)) has blocks C A^i (M_p) and, in row
//! block i and input block t, C A^{i−t−1} B (t < i) or D (t = i) (N_p).  B,
//! C, D and A are independent, so each block of C₀ is an expectation over C
//! of C · X · Cᵀ, with X an expectation over A of A^a S (A^b)ᵀ for a fixed S:
//!
//!   E_C[C X Cᵀ] = C̄ X C̄ᵀ + diag_i(Σ_j ΔC_ij² X_jj),  E_B[B Bᵀ] = B̄B̄ᵀ + diag_i(Σ_j ΔB_ij²).
//!
//! The powers of the one random A are what has no closed form: their entries
//! are polynomials of degree ≤ p in the perturbed entries of A.  They are
//! formed exactly in the probabilists' Hermite basis He_α(z), where
//! z·He_n = He_{n+1} + n He_{n−1} and E[He_α He_β] = α! δ_αβ makes every
//! second moment E[(A^a)_rc (A^b)_sd] a sum over one polynomial's terms.

use crate::ensemble::Perturbation;
use crate::error::{ParityError, require_len};
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use std::collections::BTreeMap;

/// The most Hermite terms the powers of A may hold together (about 0.5 GiB),
/// counted as n² C(v + k, k) for A^k with v perturbed entries of A.
pub const MAX_GRAM_TERMS: usize = 4_000_000;

/// A polynomial in independent standard normals in the Hermite basis:
/// multi-index (one exponent per perturbed entry of A) → coefficient.  An
/// ordered map, so that every sum runs in one order (bit-identical results).
#[derive(Debug, Clone, Default)]
struct Hermite(BTreeMap<Vec<u8>, f64>);

impl Hermite {
    fn add_scaled(&mut self, other: &Hermite, scale: f64) {
        if scale == 0.0 {
            return;
        }
        for (k, &c) in &other.0 {
            *self.0.entry(k.clone()).or_insert(0.0) += scale * c;
        }
    }

    /// z_v · self, by z He_n = He_{n+1} + n He_{n−1}, times `scale`, added to `out`.
    fn add_times_variable(&self, v: usize, scale: f64, out: &mut Hermite) {
        for (k, &c) in &self.0 {
            let mut up = k.clone();
            up[v] += 1;
            *out.0.entry(up).or_insert(0.0) += scale * c;
            if k[v] > 0 {
                let mut down = k.clone();
                down[v] -= 1;
                *out.0.entry(down).or_insert(0.0) += scale * c * f64::from(k[v]);
            }
        }
    }

    /// E[self · other] = Σ_α c_α d_α α!.
    fn expectation_of_product(&self, other: &Hermite) -> f64 {
        let (small, large) = if self.0.len() <= other.0.len() { (self, other) } else { (other, self) };
        small
            .0
            .iter()
            .filter_map(|(k, &c)| large.0.get(k).map(|&d| c * d * k.iter().map(|&e| factorial(e)).product::<f64>()))
            .sum()
    }

    /// E[self]: the coefficient of He_0.
    fn mean(&self) -> f64 {
        self.0.iter().next().filter(|(k, _)| k.iter().all(|&e| e == 0)).map_or(0.0, |(_, &c)| c)
    }
}

fn factorial(e: u8) -> f64 {
    (1..=u32::from(e)).map(f64::from).product()
}

/// C₀ = E[M̄_p M̄_pᵀ] exactly, for any order p (the module docs).
///
/// # Errors
/// Shapes of the perturbation that do not match the model; the powers of A
/// needing more than [`MAX_GRAM_TERMS`] Hermite terms (a large p with many
/// perturbed entries of A: use [`crate::estimate_gram`]).
///
/// # Accuracy
/// Exact up to rounding: the polynomials have no truncation.  Tested against
/// Gauss–Hermite quadrature of M̄_p M̄_pᵀ built by `augmented_observability`
/// (exact for these polynomials) to 1e-12, against
/// [`crate::expected_gram_order0`] at p = 0, and against [`crate::estimate_gram`]
/// within its standard errors on the F-100 model (tests/properties.rs).
///
/// [ref: seed003 eq. (4-8); beyond]
pub fn expected_gram(nominal: &StateSpace, perturbation: &Perturbation, order: usize) -> Result<Mat<f64>, ParityError> {
    let (n, ni, no) = (nominal.n_states(), nominal.n_inputs(), nominal.n_outputs());
    for (what, got, want) in [
        ("ΔA", perturbation.a().nrows(), n),
        ("ΔB", perturbation.b().ncols(), ni),
        ("ΔC", perturbation.c().nrows(), no),
        ("ΔD", perturbation.d().ncols(), ni),
    ] {
        require_len(what, want, got)?;
    }
    let powers = random_powers(nominal, perturbation, order)?;
    let (b_bar, c_bar, d_bar) = (nominal.b(), nominal.c(), nominal.d());
    // E[A^k] and T(a, b, S) = E[A^a S (A^b)ᵀ].
    let mean_power = |k: usize| Mat::from_fn(n, n, |r, c| powers[k][r * n + c].mean());
    let second = |a: usize, b: usize, s: &Mat<f64>| {
        Mat::from_fn(n, n, |r, q| {
            let mut total = 0.0;
            for c in 0..n {
                for d in 0..n {
                    if s[(c, d)] != 0.0 {
                        total += s[(c, d)] * powers[a][r * n + c].expectation_of_product(&powers[b][q * n + d]);
                    }
                }
            }
            total
        })
    };
    let through_c = |x: &Mat<f64>| {
        let dc = perturbation.c();
        let mut out = c_bar * x * c_bar.transpose();
        for i in 0..no {
            out[(i, i)] += (0..n).map(|j| dc[(i, j)].powi(2) * x[(j, j)]).sum::<f64>();
        }
        out
    };
    let with_spread = |m: fdcert_linsys::faer::MatRef<'_, f64>, spread: fdcert_linsys::faer::MatRef<'_, f64>| {
        let mut out = m * m.transpose();
        for i in 0..m.nrows() {
            out[(i, i)] += (0..m.ncols()).map(|j| spread[(i, j)].powi(2)).sum::<f64>();
        }
        out
    };
    let bbt = with_spread(b_bar, perturbation.b());
    let ddt = with_spread(d_bar, perturbation.d());
    let eye = Mat::<f64>::identity(n, n);
    let (rows_y, rows_u) = ((order + 1) * no, (order + 1) * ni);
    let mut g = Mat::<f64>::zeros(rows_y + rows_u, rows_y + rows_u);
    let mut put = |row: usize, col: usize, block: &Mat<f64>| {
        for i in 0..block.nrows() {
            for j in 0..block.ncols() {
                g[(row + i, col + j)] = block[(i, j)];
                g[(col + j, row + i)] = block[(i, j)];
            }
        }
    };
    for i in 0..=order {
        for j in i..=order {
            // The state columns: E[C A^i (A^j)ᵀ Cᵀ].
            let mut block = through_c(&second(i, j, &eye));
            // The input columns of time t <= i: C A^{i−t−1} B (t < i) or D (t = i), likewise for j.
            for t in 0..=i {
                block += &match (t < i, t < j) {
                    (true, true) => through_c(&second(i - t - 1, j - t - 1, &bbt)),
                    (false, true) => d_bar * b_bar.transpose() * mean_power(j - t - 1).transpose() * c_bar.transpose(),
                    (false, false) => ddt.clone(),
                    (true, false) => unreachable!("t <= i <= j"),
                };
            }
            put(i * no, j * no, &block);
        }
        // The identity rows of the inputs: E[N_p] blocks.
        for t in 0..=order {
            let block = match t.cmp(&i) {
                std::cmp::Ordering::Less => c_bar * mean_power(i - t - 1) * b_bar,
                std::cmp::Ordering::Equal => d_bar.to_owned(),
                std::cmp::Ordering::Greater => Mat::zeros(no, ni),
            };
            put(i * no, rows_y + t * ni, &block);
        }
    }
    for k in 0..rows_u {
        g[(rows_y + k, rows_y + k)] = 1.0;
    }
    Ok(g)
}

/// A^0 … A^max as n² Hermite polynomials each (row-major), the variables
/// being the perturbed entries of A.
fn random_powers(
    nominal: &StateSpace,
    perturbation: &Perturbation,
    max: usize,
) -> Result<Vec<Vec<Hermite>>, ParityError> {
    let n = nominal.n_states();
    let (a_bar, da) = (nominal.a(), perturbation.a());
    // variable[r·n + c] = index of z for A_rc, if perturbed.
    let mut variables = vec![None; n * n];
    let mut count = 0;
    for (idx, v) in variables.iter_mut().enumerate() {
        if da[(idx / n, idx % n)] != 0.0 {
            *v = Some(count);
            count += 1;
        }
    }
    let constant = |c: f64| {
        let mut h = Hermite::default();
        if c != 0.0 {
            h.0.insert(vec![0; count], c);
        }
        h
    };
    let mut powers = vec![(0..n * n).map(|idx| constant(f64::from(u8::from(idx / n == idx % n)))).collect::<Vec<_>>()];
    // A^k has at most C(v + k, k) terms per entry (the multi-indices of degree <= k in v variables).
    let bound: f64 =
        (1..=max).map(|k| (1..=k).map(|j| (count + j) as f64 / j as f64).product::<f64>() * (n * n) as f64).sum();
    if bound > MAX_GRAM_TERMS as f64 {
        return Err(ParityError::Unsupported(
            "the exact C₀ may need more than MAX_GRAM_TERMS polynomial terms for the powers of A (a large order \
             with many perturbed entries of A): use estimate_gram",
        ));
    }
    for _ in 0..max {
        let last = powers.last().expect("A^0");
        let mut next = vec![Hermite::default(); n * n];
        for r in 0..n {
            for c in 0..n {
                let out = &mut next[r * n + c];
                for m in 0..n {
                    let p = &last[r * n + m];
                    out.add_scaled(p, a_bar[(m, c)]);
                    if let Some(v) = variables[m * n + c] {
                        p.add_times_variable(v, da[(m, c)], out);
                    }
                }
                out.0.retain(|_, c| *c != 0.0);
            }
        }
        powers.push(next);
    }
    Ok(powers)
}
