//! Frequency weighting of the outputs (seed 003 eqs. (A-2-79)-(A-2-80)):
//! parity checks designed on ŷ = W(z) y instead of y, so that the criterion
//! weights the frequency ranges W passes.  The sensor noise passes through W
//! with the rest of y, so ŷ is no longer "model output plus white noise":
//! its statistics come from the signal model from unit white noise to
//! ẑ = [W y; u], whose spectrum is W Φ_y W* in the y block (eq. (A-2-80))
//! and whose lag covariances follow from one Lyapunov equation.

use crate::ensemble::Ensemble;
use crate::error::{ParityError, require_len};
use crate::linalg::symmetric_eigen;
use crate::redundancy::ParityCheck;
use crate::statistics::{Noise, acf, window_covariance_from_lags};
use crate::window::Window;
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{StateSpace, autocovariances, frequency_response, require_schur_stable};

/// A stable square filter W(z) on the outputs (eq. (A-2-79)), with its
/// steady-state gain W(1).
#[derive(Debug, Clone)]
pub struct OutputWeighting {
    filter: StateSpace,
    dc_gain: Mat<f64>,
}

impl OutputWeighting {
    /// W(z) = D + C (zI − A)⁻¹ B, as many inputs as outputs (one per sensor).
    ///
    /// # Errors
    /// A non-square filter, or an A that is not Schur stable (ŷ would have no
    /// stationary statistics).
    ///
    /// # Examples
    /// ```
    /// use fdcert_linsys::{StateSpace, faer::mat};
    /// use fdcert_parity::OutputWeighting;
    /// // ŷ(k) = 0.5 ŷ(k−1) + y(k): W(1) = 2.
    /// let w = StateSpace::new(mat![[0.5]].as_ref(), mat![[1.0]].as_ref(), mat![[0.5]].as_ref(),
    ///                         mat![[1.0]].as_ref(), 1.0).unwrap();
    /// let weighting = OutputWeighting::new(w).unwrap();
    /// assert!((weighting.dc_gain()[(0, 0)] - 2.0).abs() < 1e-15);
    /// ```
    ///
    /// [ref: seed003 eq. (A-2-79)]
    pub fn new(filter: StateSpace) -> Result<Self, ParityError> {
        require_len("weighting inputs (one per output)", filter.n_outputs(), filter.n_inputs())?;
        require_schur_stable("weighting A", filter.a())?;
        let response = frequency_response(&filter, &[0.0])?;
        let dc_gain = Mat::from_fn(filter.n_outputs(), filter.n_inputs(), |i, j| response[0][(i, j)].re);
        Ok(OutputWeighting { filter, dc_gain })
    }

    /// W(z).
    ///
    /// [ref: support]
    pub fn filter(&self) -> &StateSpace {
        &self.filter
    }

    /// W(1): a constant bias b e_j in y is W(1) e_j b in ŷ once W has settled.
    ///
    /// [ref: support]
    pub fn dc_gain(&self) -> MatRef<'_, f64> {
        self.dc_gain.as_ref()
    }

    /// The steady-state sensitivities of a check on ŷ to a unit bias of each
    /// sensor of y: c_j = Σ_age g_ageᵀ W(1) e_j, eq. (C-14a) with the bias
    /// direction through W(1).
    ///
    /// # Errors
    /// A check over another number of outputs than W has, or of the wrong length.
    ///
    /// [ref: seed003 eq. (C-14a); seed003 eq. (A-2-79)]
    pub fn bias_sensitivities(&self, check: &ParityCheck) -> Result<Vec<f64>, ParityError> {
        require_len("check outputs (weighting)", self.dc_gain.nrows(), check.window.outputs)?;
        let per_output = check.bias_sensitivities()?;
        Ok((0..self.dc_gain.ncols())
            .map(|j| per_output.iter().enumerate().map(|(i, s)| s * self.dc_gain[(i, j)]).sum())
            .collect())
    }
}

/// A symmetric square root S with S Sᵀ = M of a positive semidefinite M.
fn square_root(what: &'static str, m: MatRef<'_, f64>) -> Result<Mat<f64>, ParityError> {
    let (values, vectors) = symmetric_eigen(what, m)?;
    let n = values.len();
    Ok(Mat::from_fn(n, n, |i, j| (0..n).map(|k| vectors[(i, k)] * values[k].max(0.0).sqrt() * vectors[(j, k)]).sum()))
}

/// The model from unit white [ū; v̄] to z = [y; u] (u = Q^{1/2} ū,
/// v = R^{1/2} v̄, eqs. (C-1c)-(C-1d)), or to ẑ = [W y; u] when weighted.
pub(crate) fn signal_system(
    model: &StateSpace,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
) -> Result<StateSpace, ParityError> {
    let (n, nc, no) = (model.n_states(), model.n_inputs(), model.n_outputs());
    require_len("Q (controls)", nc, noise.q().nrows())?;
    require_len("R (outputs)", no, noise.r().nrows())?;
    let (sq, sr) = (square_root("Q", noise.q())?, square_root("R", noise.r())?);
    let bq = model.b() * &sq;
    let dq = model.d() * &sq;
    let b = Mat::from_fn(n, nc + no, |i, j| if j < nc { bq[(i, j)] } else { 0.0 });
    let c = Mat::from_fn(no + nc, n, |i, j| if i < no { model.c()[(i, j)] } else { 0.0 });
    let d = Mat::from_fn(no + nc, nc + no, |i, j| match (i < no, j < nc) {
        (true, true) => dq[(i, j)],
        (true, false) => sr[(i, j - nc)],
        (false, true) => sq[(i - no, j)],
        (false, false) => 0.0,
    });
    let unweighted = StateSpace::new(model.a(), b.as_ref(), c.as_ref(), d.as_ref(), model.dt())?;
    let Some(weighting) = weighting else { return Ok(unweighted) };
    require_len("weighting inputs (one per output)", no, weighting.filter.n_inputs())?;
    // diag(W(z), I) on z = [y; u] (append checks that W has the models' sample time).
    let identity = Mat::from_fn(nc, nc, |i, j| if i == j { 1.0 } else { 0.0 });
    let controls = StateSpace::gain(identity.as_ref(), model.dt())?
        .with_inputs(&[("controls", nc)])?
        .with_outputs(&[("controls", nc)])?;
    Ok(unweighted.series(&weighting.filter.append(&controls)?)?)
}

/// The ACF of eq. (C-8) for checks on the weighted signals ẑ = [W y; u] of
/// eq. (A-2-79): Σ_ℓ p_ℓ E_ℓ[Ẑ(k) Ẑ(k)ᵀ], from the lag covariances of the
/// signal model ([`fdcert_linsys::autocovariances`], one Lyapunov equation
/// per model); without a weighting, the ACF of [`acf`].
///
/// # Accuracy
/// That of the Lyapunov solution; a test finds the identity weighting equal
/// to [`acf`] within 1e-13 relative, and a property test finds wᵀ ACF w equal
/// to the quadrature of W Φ W* ([`crate::spectral_residual_variance`],
/// eq. (A-2-80)) within 1e-10 relative on random stable ensembles and filters.
///
/// # Errors
/// A window over other signals than the models', a weighting of another size,
/// Q or R of the wrong size, an unstable model (named by index).
///
/// [ref: seed003 eq. (A-2-80); seed003 eq. (C-8)]
pub fn weighted_acf(
    ensemble: &Ensemble,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
    window: &Window,
) -> Result<Mat<f64>, ParityError> {
    let Some(weighting) = weighting else { return acf(ensemble, noise, window) };
    let (_, nc, no) = ensemble.dims();
    require_len("window outputs", no, window.outputs)?;
    require_len("window controls", nc, window.controls)?;
    ensemble.expectation(|model| {
        let lags = autocovariances(&signal_system(model, noise, Some(weighting))?, window.order)?;
        Ok(window_covariance_from_lags(&lags, window, 0))
    })
}
