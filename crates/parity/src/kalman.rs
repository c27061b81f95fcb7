//! Evaluation of a nominal Kalman filter's residuals under model mismatch,
//! sensor biases and base-point errors (seed 003 Sec. 5.2, eqs. (5-20)-(5-35);
//! program KFRES, eqs. (C-16)-(C-22)).
//!
//! The filter is built on the nominal model (A, B, C, D) with the
//! measurement-update gain K (Table 5-2 is in this form; the predictor gain is
//! A K, docs/papers/seed003.md R9):  x̄(k) = A x̂(k−1) + B u(k−1),  v(k) = y(k) − C x̄(k) − D u(k),
//! x̂(k) = x̄(k) + K v(k).  Driven by a truth model ℓ with white controls u ~
//! (0, Q) and sensor noise n ~ (0, R), the augmented state x_a = [x; x̄] obeys
//! eqs. (5-22)-(5-28): x_a⁺ = F x_a + G u + K̄ (n + b), v = H x_a + M u + n + b.

use crate::distance::Gaussian;
use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid, require_len};
use crate::evaluate::{Hypothesis, SeparabilityTable, pairwise_table};
use crate::linalg::{column, require_finite};
use crate::statistics::Noise;
use fdcert_linsys::faer::linalg::solvers::Solve;
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{
    KalmanSolution, LinsysError, StateSpace, dlyap, kalman_steady_state_with_noise_input, require_schur_stable,
};

/// A steady-state Kalman filter on the nominal model.
#[derive(Debug, Clone)]
pub struct KalmanFilter {
    nominal: StateSpace,
    gain: Mat<f64>,
}

impl KalmanFilter {
    /// The filter with measurement-update gain `gain` (NS × NO).
    ///
    /// # Errors
    /// A gain of the wrong shape or with non-finite entries, or error dynamics
    /// A(I − K C) that are not Schur stable.
    ///
    /// [ref: support]
    pub fn new(nominal: &StateSpace, gain: MatRef<'_, f64>) -> Result<Self, ParityError> {
        require_len("Kalman gain rows (states)", nominal.n_states(), gain.nrows())?;
        require_len("Kalman gain columns (outputs)", nominal.n_outputs(), gain.ncols())?;
        require_finite("Kalman gain", gain)?;
        let filter = KalmanFilter { nominal: nominal.clone(), gain: gain.to_owned() };
        filter.require_stable_error_dynamics()?;
        Ok(filter)
    }

    /// The steady-state gain for process noise w ~ (0, Q_w) entering through
    /// `process_input` (x⁺ = A x + B u + G w) and sensor noise R, from the
    /// filtering Riccati equation of fdcert-linsys (Table 5-2: w is the fuel
    /// flow, G = B's first column).
    ///
    /// # Errors
    /// Those of [`fdcert_linsys::kalman_steady_state_with_noise_input`].
    ///
    /// [ref: seed003 Table 5-2]
    pub fn design(
        nominal: &StateSpace,
        process_input: MatRef<'_, f64>,
        process_covariance: MatRef<'_, f64>,
        sensor_covariance: MatRef<'_, f64>,
    ) -> Result<(Self, KalmanSolution), ParityError> {
        let solution = kalman_steady_state_with_noise_input(
            nominal.a(),
            process_input,
            nominal.c(),
            process_covariance,
            sensor_covariance,
            None,
        )?;
        Ok((KalmanFilter::new(nominal, solution.filter_gain.as_ref())?, solution))
    }

    /// K.
    ///
    /// [ref: support]
    pub fn gain(&self) -> MatRef<'_, f64> {
        self.gain.as_ref()
    }

    /// The nominal model.
    ///
    /// [ref: support]
    pub fn nominal(&self) -> &StateSpace {
        &self.nominal
    }

    /// A(I − K C): the dynamics of the estimation error.
    ///
    /// [ref: support]
    pub fn error_dynamics(&self) -> Mat<f64> {
        let n = self.nominal.n_states();
        self.nominal.a() * (Mat::<f64>::identity(n, n) - &self.gain * self.nominal.c())
    }

    /// The eigenvalues (re, im) of A(I − K C).
    fn error_eigenvalues(&self) -> Result<Vec<(f64, f64)>, ParityError> {
        let eig = self.error_dynamics().eigenvalues().map_err(|_| {
            ParityError::System(LinsysError::Decomposition {
                what: "A(I − K C)",
                decomposition: "eigenvalue iteration",
            })
        })?;
        Ok(eig.iter().map(|z| (z.re, z.im)).collect())
    }

    fn require_stable_error_dynamics(&self) -> Result<f64, ParityError> {
        Ok(require_schur_stable("A(I − K C)", self.error_dynamics().as_ref())?)
    }

    /// The "equivalent continuous-time eigenvalues" of Sec. 5.2, (λ − 1)/Δt for
    /// the eigenvalues λ of A(I − K C) (real part, imaginary part), sorted by
    /// real part.  This Euler map gives the text's −40, −6, −2, −0.8 rad/s for
    /// Table 5-2's gain; ln(λ)/Δt would give −79 for the fastest (docs/papers/seed003.md R9).
    ///
    /// # Errors
    /// The eigenvalue iteration failed.
    ///
    /// [ref: seed003 Table 5-2]
    pub fn continuous_eigenvalues(&self) -> Result<Vec<(f64, f64)>, ParityError> {
        let dt = self.nominal.dt();
        let mut out: Vec<(f64, f64)> =
            self.error_eigenvalues()?.iter().map(|(re, im)| ((re - 1.0) / dt, im / dt)).collect();
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        Ok(out)
    }

    /// The augmented system of eqs. (5-24)-(5-28) for a truth model.
    fn augmented(&self, truth: &StateSpace) -> Result<Augmented, ParityError> {
        let nom = &self.nominal;
        require_len("truth model states", nom.n_states(), truth.n_states())?;
        require_len("truth model inputs", nom.n_inputs(), truth.n_inputs())?;
        require_len("truth model outputs", nom.n_outputs(), truth.n_outputs())?;
        let n = nom.n_states();
        let (a0, b0, c0, d0) = (nom.a(), nom.b(), nom.c(), nom.d());
        let ak = a0 * &self.gain;
        let m = truth.d() - d0;
        let lower = &ak * truth.c();
        let err = self.error_dynamics();
        let f = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => truth.a()[(i, j)],
            (true, false) => 0.0,
            (false, true) => lower[(i - n, j)],
            (false, false) => err[(i - n, j - n)],
        });
        let g_low = b0 + &ak * &m;
        let g = Mat::from_fn(2 * n, nom.n_inputs(), |i, j| if i < n { truth.b()[(i, j)] } else { g_low[(i - n, j)] });
        let k_bar = Mat::from_fn(2 * n, nom.n_outputs(), |i, j| if i < n { 0.0 } else { ak[(i - n, j)] });
        let h = Mat::from_fn(nom.n_outputs(), 2 * n, |i, j| if j < n { truth.c()[(i, j)] } else { -c0[(i, j - n)] });
        Ok(Augmented { f, g, k_bar, h, m })
    }
}

/// x_a⁺ = F x_a + G u + K̄ (n + b),  v = H x_a + M u + n + b.
struct Augmented {
    f: Mat<f64>,
    g: Mat<f64>,
    k_bar: Mat<f64>,
    h: Mat<f64>,
    m: Mat<f64>,
}

/// A base-point error of one truth model: the deviations of its true base point
/// from the nominal one, δx_B, δu_B, δy_B (scaled units; eqs. (5-32)-(5-35), (C-17)).
#[derive(Debug, Clone, PartialEq)]
pub struct BasePointError {
    /// X_B^ℓ − X_B^0.
    pub state: Vec<f64>,
    /// U_B^ℓ − U_B^0.
    pub control: Vec<f64>,
    /// Y_B^ℓ − Y_B^0.
    pub output: Vec<f64>,
}

impl BasePointError {
    /// `count` independent draws of eq. (C-17): each entry N(0, 1)·(Pe/100)
    /// times the base point's entry (scaled units), from ChaCha20 seeded with
    /// `seed` (KF_SEED), drawn model by model, states then controls then outputs.
    ///
    /// # Errors
    /// A negative or non-finite percentage.
    ///
    /// [ref: seed003 eq. (C-17)]
    pub fn draw(
        state: &[f64],
        control: &[f64],
        output: &[f64],
        percent: f64,
        count: usize,
        seed: u64,
    ) -> Result<Vec<BasePointError>, ParityError> {
        if !(percent.is_finite() && percent >= 0.0) {
            return Err(invalid("base-point error percentage", percent, "finite and >= 0"));
        }
        let mut rng = <rand_chacha::ChaCha20Rng as rand::SeedableRng>::seed_from_u64(seed);
        let mut draw = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .map(|x| {
                    let z: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng);
                    z * percent / 100.0 * x
                })
                .collect()
        };
        Ok((0..count)
            .map(|_| BasePointError { state: draw(state), control: draw(control), output: draw(output) })
            .collect())
    }
}

/// Which equations turn a base-point error into residual offsets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BasePointEquations {
    /// The main-body derivation, eqs. (5-34)-(5-35): the truth model's own A_ℓ,
    /// B_ℓ, C_ℓ, D_ℓ, no mean control.  Used by default: it is derived in the
    /// text, and it puts the published PT6 entries of Table 5-7 inside the band.
    MainBody,
    /// Program KFRES as printed, eqs. (C-18)-(C-21): the nominal B, C, D in the
    /// deviations, the truth A_ℓ (reading C-18a's "A_P" as A_ℓ) and the mean
    /// control u_Bℓ driving G and D̄ (docs/papers/seed003.md R12).
    Kfres,
}

/// The steady-state residual statistics of the filter under one truth model
/// and one hypothesis: mean and lag covariances E[(v(k+i) − v̄)(v(k) − v̄)ᵀ].
#[derive(Debug, Clone)]
pub struct ResidualStatistics {
    /// v̄ (eqs. (5-29), (C-21a)).
    pub mean: Vec<f64>,
    /// Lags 0..=max_lag (eq. (C-21b), with Fⁱ — the print's F^{i−1} in the
    /// first term is an OCR slip, docs/papers/seed003.md R10).
    pub lag_covariances: Vec<Mat<f64>>,
}

/// The residual statistics of `filter` when `truth` generates the data with
/// white controls and sensor noise `noise`, a sensor bias `bias` (one entry
/// per sensor, scaled) and an optional base-point error.
///
/// Covariance: C_a = F C_a Fᵀ + G Q Gᵀ + K̄ R K̄ᵀ (eqs. (5-31), (C-20)); lag 0:
/// H C_a Hᵀ + M Q Mᵀ + R; lag i >= 1: H Fⁱ C_a Hᵀ + H F^{i−1}(G Q Mᵀ + K̄ R).
///
/// # Errors
/// Mismatched sizes, or an unstable truth model (F not Schur stable).
///
/// [ref: seed003 eqs. (5-20)-(5-31); seed003 eqs. (C-16)-(C-21)]
pub fn residual_statistics(
    filter: &KalmanFilter,
    truth: &StateSpace,
    noise: &Noise,
    bias: &[f64],
    base_point: Option<(&BasePointError, BasePointEquations)>,
    max_lag: usize,
) -> Result<ResidualStatistics, ParityError> {
    let steady = SteadyState::new(filter, truth, noise, max_lag)?;
    Ok(ResidualStatistics { mean: steady.mean(filter, truth, bias, base_point)?, lag_covariances: steady.lags })
}

/// The bias-independent part of the residual statistics of one truth model:
/// the augmented system, the lag covariances and the factored I − F.
struct SteadyState {
    aug: Augmented,
    lags: Vec<Mat<f64>>,
    lu: fdcert_linsys::faer::linalg::solvers::PartialPivLu<f64>,
}

impl SteadyState {
    fn new(filter: &KalmanFilter, truth: &StateSpace, noise: &Noise, max_lag: usize) -> Result<Self, ParityError> {
        require_len("Q (controls)", truth.n_inputs(), noise.q().nrows())?;
        require_len("R (outputs)", truth.n_outputs(), noise.r().nrows())?;
        let aug = filter.augmented(truth)?;
        let (q, r) = (noise.q(), noise.r());
        let drive = &aug.g * q * aug.g.transpose() + &aug.k_bar * r * aug.k_bar.transpose();
        let ca = dlyap(aug.f.as_ref(), drive.as_ref())?;
        let mut lags = vec![&aug.h * &ca * aug.h.transpose() + &aug.m * q * aug.m.transpose() + r];
        let cross = &aug.g * q * aug.m.transpose() + &aug.k_bar * r;
        // h_f = H F^(i-1) as i runs from 1.
        let mut h_f = aug.h.clone();
        for _ in 1..=max_lag {
            let term = &h_f * &cross;
            h_f = &h_f * &aug.f;
            lags.push(&h_f * &ca * aug.h.transpose() + term);
        }
        let n2 = aug.f.nrows();
        let lu = (Mat::<f64>::identity(n2, n2) - &aug.f).partial_piv_lu();
        Ok(SteadyState { aug, lags, lu })
    }

    /// v̄ = H (I − F)⁻¹ (drive) + offsets + b.
    fn mean(
        &self,
        filter: &KalmanFilter,
        truth: &StateSpace,
        bias: &[f64],
        base_point: Option<(&BasePointError, BasePointEquations)>,
    ) -> Result<Vec<f64>, ParityError> {
        let no = truth.n_outputs();
        require_len("bias (one entry per sensor)", no, bias.len())?;
        let aug = &self.aug;
        let n2 = aug.f.nrows();
        let mut x_drive = &aug.k_bar * column(bias);
        let mut v_offset = column(bias);
        if let Some((bp, equations)) = base_point {
            let n = truth.n_states();
            require_len("base-point state error", n, bp.state.len())?;
            require_len("base-point control error", truth.n_inputs(), bp.control.len())?;
            require_len("base-point output error", no, bp.output.len())?;
            let (dx, du, dy) = (column(&bp.state), column(&bp.control), column(&bp.output));
            let nom = filter.nominal();
            let eye = Mat::<f64>::identity(n, n);
            match equations {
                BasePointEquations::MainBody => {
                    // b_v = δy − C_ℓ δx − D_ℓ δu;  b_a = [(I − A_ℓ) δx − B_ℓ δu; A K b_v].
                    let b_v = &dy - truth.c() * &dx - truth.d() * &du;
                    let top = (&eye - truth.a()) * &dx - truth.b() * &du;
                    let low = nom.a() * &filter.gain * &b_v;
                    x_drive += Mat::from_fn(n2, 1, |i, _| if i < n { top[(i, 0)] } else { low[(i - n, 0)] });
                    v_offset += &b_v;
                }
                BasePointEquations::Kfres => {
                    // δx_B = (I − A_ℓ) x_B − B u_B, δy_B = y_B − C x_B − D u_B (nominal B, C, D);
                    // x̄ = (I − F)⁻¹[G u_B + K̄ δy_B + (δx_B; 0)], v̄ += M u_B + δy_B.
                    let dxb = (&eye - truth.a()) * &dx - nom.b() * &du;
                    let dyb = &dy - nom.c() * &dx - nom.d() * &du;
                    x_drive += &aug.g * &du + &aug.k_bar * &dyb;
                    x_drive += Mat::from_fn(n2, 1, |i, _| if i < n { dxb[(i, 0)] } else { 0.0 });
                    v_offset += &aug.m * &du + &dyb;
                }
            }
        }
        let x_mean = self.lu.solve(&x_drive);
        let v = &aug.h * &x_mean + &v_offset;
        let mean: Vec<f64> = (0..no).map(|i| v[(i, 0)]).collect();
        if mean.iter().any(|x| !x.is_finite()) {
            return Err(invalid("residual mean (I − F singular)", f64::NAN, "finite"));
        }
        Ok(mean)
    }
}

/// The moment-matched Gaussians of the lag-0 residual over an ensemble of
/// truth models, one per bias vector (eq. (C-22)): mean Σ p_ℓ v̄^ℓ, covariance
/// Σ p_ℓ [C_v^ℓ + v̄^ℓ v̄^ℓᵀ] − v̄ v̄ᵀ.  `base_points[ℓ]` is model ℓ's
/// base-point error, if any.
///
/// # Errors
/// As [`residual_statistics`], with the failing model's index.
///
/// [ref: seed003 eq. (C-22)]
pub fn ensemble_residuals(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    biases: &[Vec<f64>],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
) -> Result<Vec<Gaussian>, ParityError> {
    ensemble_residuals_observed(filter, ensemble, noise, biases, base_points, None)
}

/// `(models done, models)` after each truth model, for a progress bar.
pub type ModelProgress<'p> = Option<&'p dyn Fn(usize, usize)>;

/// [`ensemble_residuals`], reporting each model to `progress`; the result
/// does not depend on it.
///
/// # Errors
/// As [`ensemble_residuals`].
///
/// [ref: seed003 eq. (C-22)]
pub fn ensemble_residuals_observed(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    biases: &[Vec<f64>],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
    progress: ModelProgress<'_>,
) -> Result<Vec<Gaussian>, ParityError> {
    let lag0 = |steady: &SteadyState, mean: Vec<f64>| Gaussian::new(mean, steady.lags[0].as_ref());
    ensemble_hypotheses(filter, ensemble, noise, biases, base_points, 0, progress, lag0)
}

/// Every hypothesis (bias vector) moment-matched over the ensemble: for each
/// truth model, its steady state with lags up to `max_lag` and each bias's
/// residual mean, turned into a Gaussian by `density`; `progress` after each model.
///
/// # Errors
/// As [`ensemble_residuals`], and those of `density`.
#[allow(clippy::too_many_arguments)]
fn ensemble_hypotheses(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    biases: &[Vec<f64>],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
    max_lag: usize,
    progress: ModelProgress<'_>,
    density: impl Fn(&SteadyState, Vec<f64>) -> Result<Gaussian, ParityError>,
) -> Result<Vec<Gaussian>, ParityError> {
    let l = ensemble.models().len();
    if let Some((all, _)) = base_points {
        require_len("base-point errors (one per model)", l, all.len())?;
    }
    let mut components: Vec<Vec<(f64, Gaussian)>> = vec![Vec::with_capacity(l); biases.len()];
    for (index, (model, &w)) in ensemble.models().iter().zip(ensemble.weights()).enumerate() {
        let named = |e: ParityError| match e {
            ParityError::System(source) => ParityError::Model { index, source },
            other => other,
        };
        let steady = SteadyState::new(filter, model, noise, max_lag).map_err(named)?;
        let bp = base_points.map(|(all, eq)| (&all[index], eq));
        for (bias, out) in biases.iter().zip(components.iter_mut()) {
            let mean = steady.mean(filter, model, bias, bp).map_err(named)?;
            out.push((w, density(&steady, mean)?));
        }
        if let Some(report) = progress {
            report(index + 1, l);
        }
    }
    components.iter().map(|c| Gaussian::moment_match(c)).collect()
}

/// The longest WSSR window [`wssr_separability`] takes: its N lag
/// covariances are held per truth model.
pub const MAX_WSSR_WINDOW: usize = 100_000;

/// KFRES: the pairwise Bhattacharyya table of the filter's residuals over no
/// failure and a ± bias of the design size on each sensor (hypotheses −NO … NO
/// as in PARCEV), each hypothesis moment-matched over the ensemble.
///
/// # Errors
/// As [`ensemble_residuals`], or bias sizes not one per sensor.
///
/// [ref: seed003 eq. (C-22); seed003 Tables 5-3 to 5-7]
pub fn kalman_separability(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    bias_sizes: &[f64],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
) -> Result<SeparabilityTable, ParityError> {
    kalman_separability_observed(filter, ensemble, noise, bias_sizes, base_points, None)
}

/// [`kalman_separability`], reporting each truth model to `progress` (the
/// work is one steady-state solve per model); the result does not depend on it.
///
/// # Errors
/// As [`kalman_separability`].
///
/// [ref: seed003 eq. (C-22); seed003 Tables 5-3 to 5-7]
pub fn kalman_separability_observed(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    bias_sizes: &[f64],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
    progress: ModelProgress<'_>,
) -> Result<SeparabilityTable, ParityError> {
    let (hypotheses, biases) = sensor_bias_hypotheses(ensemble, bias_sizes)?;
    let gaussians = ensemble_residuals_observed(filter, ensemble, noise, &biases, base_points, progress)?;
    pairwise_table(hypotheses, gaussians)
}

/// Hypotheses −NO … NO and their bias vectors: none for 0, ± the design size
/// on sensor |h| for h ≠ 0 (PARCEV's order).
fn sensor_bias_hypotheses(
    ensemble: &Ensemble,
    bias_sizes: &[f64],
) -> Result<(Vec<Hypothesis>, Vec<Vec<f64>>), ParityError> {
    let (_, _, no) = ensemble.dims();
    require_len("bias failure magnitudes (one per sensor)", no, bias_sizes.len())?;
    let no_i = no as i32;
    let hypotheses: Vec<Hypothesis> = (-no_i..=no_i).collect();
    let biases = hypotheses
        .iter()
        .map(|&h| {
            let mut bias = vec![0.0; no];
            if h != 0 {
                let j = h.unsigned_abs() as usize - 1;
                bias[j] = f64::from(h.signum()) * bias_sizes[j];
            }
            bias
        })
        .collect();
    Ok((hypotheses, biases))
}

/// The distinguishability of the sensor-bias failures in the WSSR statistic
/// of the filter's residuals (seed 003 Sec. 5.2.4): d = Σ_{j<N} v(k+j)ᵀ W⁻¹
/// v(k+j) over `window` = N samples (eq. (5-36)), W the residual covariance
/// the filter expects (C_v⁰ of its nominal model, eq. (5-31)).  Under each
/// hypothesis and truth model d has the corrected moments of
/// [`crate::wssr_moments`] (eqs. (5-37), (5-38) with the residual's mean and
/// correlation); each hypothesis is the ensemble's moment-matched mixture,
/// taken as Gaussian as Sec. 5.2.4 does for 15 degrees of freedom and more,
/// and the table holds the pairwise distances of those scalar Gaussians.
///
/// # Errors
/// As [`kalman_separability`], and N = 0 or above [`MAX_WSSR_WINDOW`].
///
/// # Accuracy
/// The moments are exact for the Gaussian residual (tests/kalman.rs checks
/// them against a simulation of the plant and the filter); the distances are
/// those of the Gaussian approximation of d, whose error the table does not
/// bound (d is a weighted sum of non-central χ² terms).
///
/// [ref: seed003 Sec. 5.2.4; seed003 eqs. (5-36)-(5-38)]
pub fn wssr_separability(
    filter: &KalmanFilter,
    ensemble: &Ensemble,
    noise: &Noise,
    bias_sizes: &[f64],
    base_points: Option<(&[BasePointError], BasePointEquations)>,
    window: usize,
    progress: ModelProgress<'_>,
) -> Result<SeparabilityTable, ParityError> {
    if window == 0 || window > MAX_WSSR_WINDOW {
        return Err(invalid("WSSR window N", window as f64, "in 1..=100000 samples (its N lag covariances are held)"));
    }
    let (hypotheses, biases) = sensor_bias_hypotheses(ensemble, bias_sizes)?;
    let expected = SteadyState::new(filter, filter.nominal(), noise, 0)?;
    let factor = crate::linalg::cholesky("nominal residual covariance W", expected.lags[0].as_ref())?;
    let eye = Mat::<f64>::identity(factor.nrows(), factor.nrows());
    let w_inv = crate::linalg::symmetrized(crate::linalg::cholesky_solve(factor.as_ref(), eye.as_ref()).as_ref());
    let statistic = |steady: &SteadyState, mean: Vec<f64>| {
        let d = crate::wssr_moments(&steady.lags, &mean, w_inv.as_ref(), window)?;
        Gaussian::new(vec![d.mean], Mat::from_fn(1, 1, |_, _| d.variance).as_ref())
    };
    let gaussians =
        ensemble_hypotheses(filter, ensemble, noise, &biases, base_points, window - 1, progress, statistic)?;
    pairwise_table(hypotheses, gaussians)
}
