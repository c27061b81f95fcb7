//! Model ensembles {(p_ℓ, A_ℓ, B_ℓ, C_ℓ, D_ℓ)}: the finite description of model
//! uncertainty of seed 003 eqs. (4-1)-(4-2), given explicitly or drawn by
//! Gaussian perturbation of every matrix entry (eq. (C-2), program DESIGN).

use crate::error::{ParityError, invalid, require_len};
use crate::linalg::require_finite;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::{Mat, MatRef};
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

/// Element standard deviations (ΔA, ΔB, ΔC, ΔD) of a model's uncertainty
/// (seed 003 Table 4-1, eq. (C-2a)); zero entries stay unperturbed.
#[derive(Debug, Clone, PartialEq)]
pub struct Perturbation {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
}

impl Perturbation {
    /// Checks the shapes against `nominal` and that every entry is finite and >= 0.
    ///
    /// # Errors
    /// [`ParityError::Dimension`] naming the matrix, or [`ParityError::InvalidParameter`]
    /// for a negative or non-finite standard deviation.
    ///
    /// [ref: seed003 eq. (C-2)]
    pub fn new(
        nominal: &StateSpace,
        del_a: MatRef<'_, f64>,
        del_b: MatRef<'_, f64>,
        del_c: MatRef<'_, f64>,
        del_d: MatRef<'_, f64>,
    ) -> Result<Self, ParityError> {
        for (what, del, like) in [
            ("ΔA", del_a, nominal.a()),
            ("ΔB", del_b, nominal.b()),
            ("ΔC", del_c, nominal.c()),
            ("ΔD", del_d, nominal.d()),
        ] {
            require_len(what, like.nrows(), del.nrows())?;
            require_len(what, like.ncols(), del.ncols())?;
            require_finite(what, del)?;
            for j in 0..del.ncols() {
                for i in 0..del.nrows() {
                    if del[(i, j)] < 0.0 {
                        return Err(invalid(what, del[(i, j)], "a standard deviation >= 0"));
                    }
                }
            }
        }
        Ok(Perturbation { a: del_a.to_owned(), b: del_b.to_owned(), c: del_c.to_owned(), d: del_d.to_owned() })
    }

    /// ΔA.
    ///
    /// [ref: support]
    pub fn a(&self) -> MatRef<'_, f64> {
        self.a.as_ref()
    }
    /// ΔB.
    ///
    /// [ref: support]
    pub fn b(&self) -> MatRef<'_, f64> {
        self.b.as_ref()
    }
    /// ΔC.
    ///
    /// [ref: support]
    pub fn c(&self) -> MatRef<'_, f64> {
        self.c.as_ref()
    }
    /// ΔD.
    ///
    /// [ref: support]
    pub fn d(&self) -> MatRef<'_, f64> {
        self.d.as_ref()
    }

    /// One model A + δA, B + δB, C + δC, D + δD with independent δ entries
    /// N(0, Δ²), drawn row by row from A, then B, C, D (one standard normal per
    /// entry, zero-Δ entries included, so the stream does not depend on Δ).
    fn draw(&self, nominal: &StateSpace, rng: &mut ChaCha20Rng) -> Result<StateSpace, ParityError> {
        let mut perturb = |m: MatRef<'_, f64>, del: &Mat<f64>| {
            let mut out = m.to_owned();
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    let z: f64 = StandardNormal.sample(rng);
                    out[(i, j)] += del[(i, j)] * z;
                }
            }
            out
        };
        let a = perturb(nominal.a(), &self.a);
        let b = perturb(nominal.b(), &self.b);
        let c = perturb(nominal.c(), &self.c);
        let d = perturb(nominal.d(), &self.d);
        Ok(StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), nominal.dt())?)
    }
}

/// L models with prior probabilities p_ℓ (seed 003 eqs. (4-1)-(4-2), (C-2b)).
#[derive(Debug, Clone)]
pub struct Ensemble {
    models: Vec<StateSpace>,
    weights: Vec<f64>,
}

/// How far the weights may sum from one (they are then renormalised).
const WEIGHT_SUM_TOL: f64 = 1e-9;

/// The largest ensemble drawn by [`Ensemble::perturbed`].
pub const MAX_ENSEMBLE: usize = 1_000_000;

impl Ensemble {
    /// An ensemble of given models and weights.
    ///
    /// # Errors
    /// No models, a length mismatch, models of different dimensions, or weights
    /// that are negative, non-finite or do not sum to 1 within 1e-9.
    ///
    /// [ref: seed003 eq. (4-1)]
    pub fn new(models: Vec<StateSpace>, weights: Vec<f64>) -> Result<Self, ParityError> {
        let first = models.first().ok_or(ParityError::Dimension { what: "ensemble models", expected: 1, found: 0 })?;
        require_len("ensemble weights", models.len(), weights.len())?;
        for m in &models {
            require_len("ensemble model states", first.n_states(), m.n_states())?;
            require_len("ensemble model inputs", first.n_inputs(), m.n_inputs())?;
            require_len("ensemble model outputs", first.n_outputs(), m.n_outputs())?;
        }
        for &w in &weights {
            if !(w >= 0.0 && w.is_finite()) {
                return Err(invalid("ensemble weight", w, "finite and >= 0"));
            }
        }
        let total: f64 = weights.iter().sum();
        if (total - 1.0).abs() > WEIGHT_SUM_TOL {
            return Err(invalid("sum of the ensemble weights", total, "1"));
        }
        let weights = weights.iter().map(|w| w / total).collect();
        Ok(Ensemble { models, weights })
    }

    /// Equally likely models, p_ℓ = 1/L (eq. (C-2b) as DESIGN uses it).
    ///
    /// # Errors
    /// As [`Ensemble::new`].
    ///
    /// [ref: seed003 eq. (C-2b)]
    pub fn uniform(models: Vec<StateSpace>) -> Result<Self, ParityError> {
        let l = models.len().max(1);
        Self::new(models, vec![1.0 / l as f64; l])
    }

    /// `size` equally likely models drawn by eq. (C-2a) from a ChaCha20 stream
    /// seeded with `seed`; with `include_nominal` (DESIGN's TRUE_MODEL) the
    /// first model is the unperturbed one and `size - 1` are drawn.
    ///
    /// # Errors
    /// `size` = 0.
    ///
    /// [ref: seed003 eq. (C-2a)]
    pub fn perturbed(
        nominal: &StateSpace,
        perturbation: &Perturbation,
        size: usize,
        seed: u64,
        include_nominal: bool,
    ) -> Result<Self, ParityError> {
        if size == 0 || size > MAX_ENSEMBLE {
            return Err(invalid(
                "ensemble size",
                size as f64,
                "in 1..=1000000 (each model is held in memory; larger ensembles add nothing to the percentiles)",
            ));
        }
        let mut rng = ChaCha20Rng::seed_from_u64(seed);
        let mut models = Vec::with_capacity(size);
        if include_nominal {
            models.push(nominal.clone());
        }
        while models.len() < size {
            models.push(perturbation.draw(nominal, &mut rng)?);
        }
        Self::uniform(models)
    }

    /// The ensemble without its models whose A is not Schur stable (they have
    /// no stationary statistics), renormalised, and the indices of those
    /// removed — for callers that choose to skip them and must report how many.
    ///
    /// # Errors
    /// Every model is unstable, or an eigenvalue iteration failed.
    ///
    /// [ref: beyond]
    pub fn without_unstable(&self) -> Result<(Ensemble, Vec<usize>), ParityError> {
        let mut kept = Vec::new();
        let mut weights = Vec::new();
        let mut removed = Vec::new();
        for (index, (m, &w)) in self.models.iter().zip(&self.weights).enumerate() {
            let eig = m.a().eigenvalues().map_err(|_| ParityError::Model {
                index,
                source: fdcert_linsys::LinsysError::Decomposition { what: "A", decomposition: "eigenvalue iteration" },
            })?;
            if eig.iter().all(|z| z.re.hypot(z.im) < 1.0) {
                kept.push(m.clone());
                weights.push(w);
            } else {
                removed.push(index);
            }
        }
        let total: f64 = weights.iter().sum();
        if kept.is_empty() {
            return Err(invalid("stable models in the ensemble", 0.0, "at least 1"));
        }
        Ok((Ensemble::new(kept, weights.iter().map(|w| w / total).collect())?, removed))
    }

    /// The models.
    ///
    /// [ref: support]
    pub fn models(&self) -> &[StateSpace] {
        &self.models
    }

    /// Their prior probabilities (summing to one).
    ///
    /// [ref: support]
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// Number of states, controls and outputs (NS, NC, NO).
    ///
    /// [ref: support]
    pub fn dims(&self) -> (usize, usize, usize) {
        let m = &self.models[0];
        (m.n_states(), m.n_inputs(), m.n_outputs())
    }

    /// (p_ℓ, f(model ℓ)) for every model, in model order; an error names the model.
    pub(crate) fn per_model<T, F>(&self, f: F) -> Result<Vec<(f64, T)>, ParityError>
    where
        F: Fn(&StateSpace) -> Result<T, ParityError>,
    {
        self.models
            .iter()
            .zip(&self.weights)
            .enumerate()
            .map(|(index, (model, &w))| {
                let value = f(model).map_err(|e| match e {
                    ParityError::System(source) => ParityError::Model { index, source },
                    other => other,
                })?;
                Ok((w, value))
            })
            .collect()
    }

    /// E_ℓ{f(model ℓ)} = Σ p_ℓ f(ℓ), summed in model order; an error names the model.
    pub(crate) fn expectation<F>(&self, f: F) -> Result<Mat<f64>, ParityError>
    where
        F: Fn(&StateSpace) -> Result<Mat<f64>, ParityError>,
    {
        let mut total: Option<Mat<f64>> = None;
        for (w, value) in self.per_model(f)? {
            match total.as_mut() {
                None => total = Some(value * w),
                Some(t) => *t += value * w,
            }
        }
        Ok(total.expect("an ensemble has at least one model"))
    }
}
