//! Robust ARMA and AR models of the sensors (seed 003 Sec. 5.2.3, Table 5-8;
//! Appendix B, eqs. (B-3), (B-9)-(B-18)).

use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid};
use crate::linalg::symmetric_eigen;
use crate::redundancy::{GramMethod, gram, robust_residual};
use crate::statistics::Noise;
use crate::window::Window;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;

/// The robust ARMA model of one sensor: the most robust parity check of order
/// p of its multi-input single-output subsystem (robust redundancy, null-space
/// C₀; Table 5-8).  Row r of the model is sample k − p + r.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmaModel {
    /// The sensor (0-based).
    pub sensor: usize,
    /// The smallest eigenvalue of the subsystem's C₀ (Table 5-8's metric).
    pub metric: f64,
    /// Coefficients of y_i(k − p), …, y_i(k) ("AR").
    pub ar: Vec<f64>,
    /// Coefficients of u(k − p + r) in row r ("MA"), (p + 1) × NC.
    pub ma: Mat<f64>,
}

fn single_output(model: &StateSpace, sensor: usize) -> Result<StateSpace, ParityError> {
    let c = Mat::from_fn(1, model.n_states(), |_, j| model.c()[(sensor, j)]);
    let d = Mat::from_fn(1, model.n_inputs(), |_, j| model.d()[(sensor, j)]);
    Ok(StateSpace::new(model.a(), model.b(), c.as_ref(), d.as_ref(), model.dt())?)
}

/// The robust ARMA model of order `order` of sensor `sensor` (Table 5-8:
/// p = 5), signed so that its y_i(k) coefficient is positive when non-zero.
///
/// # Errors
/// A bad sensor index.
///
/// [ref: seed003 Table 5-8; seed003 eqs. (B-9)-(B-18)]
pub fn miso_arma(ensemble: &Ensemble, sensor: usize, order: usize) -> Result<ArmaModel, ParityError> {
    let (_, nc, no) = ensemble.dims();
    if sensor >= no {
        return Err(ParityError::Dimension { what: "sensor index (0-based)", expected: no, found: sensor });
    }
    let models = ensemble.models().iter().map(|m| single_output(m, sensor)).collect::<Result<Vec<_>, _>>()?;
    let sub = Ensemble::new(models, ensemble.weights().to_vec())?;
    let window = Window::new(order, 1, nc);
    let c0 = gram(&sub, order, GramMethod::NullSpace, &Noise::diagonal(&vec![0.0; nc], &[0.0])?)?;
    let mut best = robust_residual(c0.as_ref(), &window, 1)?.remove(0);
    if best.coefficients[order] < 0.0 {
        best.coefficients.iter_mut().for_each(|x| *x = -*x);
    }
    let w = &best.coefficients;
    Ok(ArmaModel {
        sensor,
        metric: best.metric,
        ar: (0..=order).map(|r| w[window.output_index(r, 0)]).collect(),
        ma: Mat::from_fn(order + 1, nc, |r, j| w[window.control_index(r, j)]),
    })
}

/// The robust AR predictor ŷ(k) = Σ_{j=1}^{p} φ_j y(k − j) of Appendix B for
/// x⁺ = A_ℓ x, y = C_ℓ x (eqs. (B-9)-(B-18)).
#[derive(Debug, Clone, PartialEq)]
pub struct ArPredictor {
    /// Φ = [φ₁ | … | φ_p], m × p·m.
    pub phi: Mat<f64>,
    /// The rank of C̄ used (C̄ is singular without model error: then the
    /// minimum-norm solution on its range is returned).
    pub rank: usize,
    /// E_ℓ ‖C_ℓ A_ℓ^p − Σ φ_j C_ℓ A_ℓ^{p−j}‖²_F at Φ (eq. (B-12), the state-free cost).
    pub cost: f64,
}

/// Eigenvalues of C̄ below this fraction of the largest count as zero.
const RANK_TOL: f64 = 1e-12;

/// Solves the normal equations C̄ φ_iᵀ = b̄_i of eq. (B-18), with
/// M_ℓ = [C_ℓ A_ℓ^{p−1}; …; C_ℓ] (B-13), C̄ = E_ℓ[M_ℓ M_ℓᵀ] (B-16) and b̄_i =
/// E_ℓ[M_ℓ (row i of C_ℓ A_ℓ^p)ᵀ] (B-14, B-17): Φ = E[C A^p Mᵀ] C̄⁺.
///
/// # Errors
/// `order` = 0.
///
/// [ref: seed003 eq. (B-18)]
pub fn robust_ar_predictor(ensemble: &Ensemble, order: usize) -> Result<ArPredictor, ParityError> {
    if order == 0 {
        return Err(invalid("AR order p", 0.0, "at least 1"));
    }
    let (_, _, m) = ensemble.dims();
    // M_ℓ and C_ℓ A_ℓ^p of each model.
    let pieces = |model: &StateSpace| {
        let mut powers = vec![model.c().to_owned()];
        for _ in 0..order {
            let next = powers.last().expect("non-empty") * model.a();
            powers.push(next);
        }
        let n = model.n_states();
        let mm = Mat::from_fn(order * m, n, |r, c| powers[order - 1 - r / m][(r % m, c)]);
        (mm, powers[order].clone())
    };
    let c_bar = ensemble.expectation(|model| {
        let (mm, _) = pieces(model);
        Ok(&mm * mm.transpose())
    })?;
    let b_bar = ensemble.expectation(|model| {
        let (mm, cap) = pieces(model);
        Ok(&cap * mm.transpose())
    })?;
    let (values, vectors) = symmetric_eigen("C̄", c_bar.as_ref())?;
    let top = values.last().copied().unwrap_or(0.0);
    let keep: Vec<usize> = (0..values.len()).filter(|&k| values[k] > RANK_TOL * top).collect();
    // Φ = b̄ C̄⁺ with C̄⁺ = Σ_k v_k v_kᵀ / λ_k over the kept eigenpairs.
    let dim = c_bar.nrows();
    let pinv =
        Mat::from_fn(dim, dim, |i, j| keep.iter().map(|&k| vectors[(i, k)] * vectors[(j, k)] / values[k]).sum::<f64>());
    let phi = &b_bar * &pinv;
    let cost = ensemble.expectation(|model| {
        let (mm, cap) = pieces(model);
        let e = &cap - &phi * &mm;
        let s: f64 =
            (0..e.nrows()).flat_map(|i| (0..e.ncols()).map(move |j| (i, j))).map(|(i, j)| e[(i, j)].powi(2)).sum();
        Ok(Mat::from_fn(1, 1, |_, _| s))
    })?[(0, 0)];
    Ok(ArPredictor { phi, rank: keep.len(), cost })
}
