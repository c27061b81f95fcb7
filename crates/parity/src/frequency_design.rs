//! The report's frequency-domain algorithm for a parity transformation of
//! order p (seed 003 Appendix A, steps a-c after eq. (A-2-78)): the best
//! filter at one frequency ω is made of the eigenvectors of the smallest
//! eigenvalues of the average spectrum Φ(ω) (eq. (A-2-78)); sampling Φ at a
//! few frequencies and going back to p + 1 coefficients gives an approximate
//! moving-average filter from eigen-problems of the signal dimension only,
//! where the time-domain design solves one of (p + 1) times that size.
//!
//! The printed steps need three readings, taken here and stated in
//! docs/papers/seed003.md:
//! - step (a) prints p + 1 points ω_j = 2πj/p, j = 0…p, of which the first and
//!   the last coincide; the points here are the N distinct ω_n = 2πn/N with
//!   N = p + 1 by default;
//! - the report uses the eigenvectors "directly" as the coefficients G_j; the
//!   coefficients here are the inverse DFT of the sampled responses, which for
//!   N = p + 1 are exactly p + 1 coefficients whose frequency response passes
//!   through the samples (for N > p + 1, the report's "alternate method",
//!   kept to the p + 1 causal coefficients);
//! - an eigenvector of the Hermitian Φ(ω) has an arbitrary phase; each is
//!   turned so that its largest entry is real and positive, and the samples at
//!   −ω are the conjugates of those at ω, so the coefficients are real.

use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid, require_len};
use crate::linalg::quadratic;
use crate::redundancy::{ParityCheck, column_check};
use crate::spectral::MAX_SPECTRAL_POINTS;
use crate::statistics::Noise;
use crate::weighting::{OutputWeighting, signal_system, weighted_acf};
use crate::window::Window;
use fdcert_linsys::faer::{Mat, MatRef, Side, c64};
use fdcert_linsys::{output_spectrum, require_schur_stable};
use std::f64::consts::PI;

/// Eigenvalues of the average spectrum at or below this fraction of its
/// largest are refused: step (b) scales by λ^{-1/2}, and an eigenvalue this
/// small relative to the spectrum is not resolved in double precision.
const RESOLVED_EIGENVALUE: f64 = 1e-12;

/// The report's frequency-sampled parity design (steps a-c after eq.
/// (A-2-78)) over `window`, one check per signal of the window's sample
/// (NO + NC of them), ascending in metric:
///
/// a. the average spectrum Φ(ω_n) = Σ_ℓ p_ℓ Φ_zℓ(ω_n) of z = [y; u] (eqs.
///    (A-2-76), (A-2-78)), or of [W y; u] with a `weighting` (eq. (A-2-80)),
///    at ω_n = 2πn/N, n = 0…N − 1, N = `points`;
/// b. at each ω_n the unit eigenvectors v_i(ω_n) of Φ(ω_n), eigenvalues
///    λ_i(ω_n) ascending, scaled by λ_i(ω_n)^{-1/2}: check i's sampled
///    response is conj(v_i) λ_i^{-1/2}, which makes the sampled spectrum of
///    its residual flat (equal to one), so the scaled design leans toward a
///    whitening filter rather than toward the smallest variance;
/// c. the coefficients of lags 0…p by the inverse DFT of the N samples,
///    normalised so that Σ_j g_ijᵀ g_ij = 1 (the printed "i = 1…p" means the
///    t columns).  The columns are not made orthogonal, as in the report, so
///    the constraint (A-2-77) holds on the diagonal only.
///
/// Each check's metric is its exact residual variance wᵀ C₀ w under the ACF
/// C₀ of [`weighted_acf`], so it can be ranked with the time-domain design:
/// by Rayleigh's principle every metric is at least the smallest eigenvalue
/// of C₀, the time-domain optimum (eq. (A-2-49)).
///
/// # Accuracy
/// The coefficients are exact (to rounding) for the algorithm as stated; how
/// far the checks are from the time-domain optimum is the method's, not the
/// arithmetic's.  A hand case (a first-order weighting, p = 1, N = 2) gives
/// the whitening filter [−a, 1]/√(1 + a²) and metric 1/(1 + a²) to 1e-14;
/// property tests on random ensembles find every metric at or above the
/// optimum and, for N = p + 1, each check's residual spectrum equal across
/// the samples within 1e-9 relative and two checks uncorrelated there.
///
/// # Errors
/// `points` below p + 1 or above [`MAX_SPECTRAL_POINTS`]; a window over other
/// signals than the models'; an unstable model (named by index); an
/// eigenvalue of Φ(ω_n) at or below 1e-12 of its largest (a signal without
/// noise, such as a control with zero variance, or an exact relation with no
/// sensor noise: step (b) cannot scale it).
///
/// # Examples
/// ```
/// use fdcert_linsys::{StateSpace, faer::mat};
/// use fdcert_parity::{Ensemble, Noise, Window, frequency_sampled_checks};
/// // Two sensors of one noisy state: y = [x; x] + v, x⁺ = 0.5 x + u.
/// let sys = StateSpace::new(mat![[0.5]].as_ref(), mat![[1.0]].as_ref(), mat![[1.0], [1.0]].as_ref(),
///                           mat![[0.0], [0.0]].as_ref(), 1.0).unwrap();
/// let ensemble = Ensemble::uniform(vec![sys]).unwrap();
/// let noise = Noise::diagonal(&[1.0], &[1e-2, 1e-2]).unwrap();
/// let checks = frequency_sampled_checks(&ensemble, &noise, None, &Window::new(1, 2, 1), 2).unwrap();
/// // The best check compares the two sensors: y₁ − y₂ = v₁ − v₂, variance 2e-2 spread over the window.
/// assert_eq!(checks.len(), 3);
/// assert!(checks[0].metric < 2e-2);
/// ```
///
/// [ref: seed003 eq. (A-2-78); seed003 eq. (A-2-80)]
pub fn frequency_sampled_checks(
    ensemble: &Ensemble,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
    window: &Window,
    points: usize,
) -> Result<Vec<ParityCheck>, ParityError> {
    let c0 = weighted_acf(ensemble, noise, weighting, window)?;
    sampled_checks(ensemble, noise, weighting, window, points, c0.as_ref())
}

/// [`frequency_sampled_checks`] with the ACF C₀ of its window given (DESIGN
/// has it already), for the metrics.
pub(crate) fn sampled_checks(
    ensemble: &Ensemble,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
    window: &Window,
    points: usize,
    c0: MatRef<'_, f64>,
) -> Result<Vec<ParityCheck>, ParityError> {
    let (_, nc, no) = ensemble.dims();
    require_len("window outputs", no, window.outputs)?;
    require_len("window controls", nc, window.controls)?;
    let order = window.order;
    if points <= order || points > MAX_SPECTRAL_POINTS {
        return Err(invalid("frequency points N", points as f64, "between p + 1 and 65536"));
    }
    let signals = no + nc;
    // ω_n for n = 0…⌊N/2⌋: the others are the conjugate samples at −ω_n.
    let omegas: Vec<f64> = (0..=points / 2).map(|n| 2.0 * PI * n as f64 / points as f64).collect();
    let average = average_spectrum(ensemble, noise, weighting, &omegas, signals)?;
    // responses[n][i]: check i's sampled response at ω_n (step b).
    let mut responses: Vec<Vec<Vec<c64>>> = Vec::with_capacity(omegas.len());
    for phi in &average {
        let evd = phi.self_adjoint_eigen(Side::Lower).map_err(|e| ParityError::NotPositiveDefinite {
            what: "the average spectrum Φ(ω)",
            detail: format!("eigendecomposition failed: {e:?}"),
        })?;
        let values: Vec<f64> = evd.S().column_vector().iter().map(|x| x.re).collect();
        let largest = values.iter().copied().fold(0.0_f64, f64::max);
        let mut at_n = Vec::with_capacity(signals);
        for (i, &lambda) in values.iter().enumerate() {
            if lambda.is_nan() || lambda <= RESOLVED_EIGENVALUE * largest {
                return Err(invalid(
                    "eigenvalue of the average spectrum Φ(ω)",
                    lambda,
                    "above 1e-12 of its largest: step (b) scales by λ^(-1/2); give every sensor and control a \
                     positive noise variance",
                ));
            }
            let v: Vec<c64> = (0..signals).map(|k| evd.U()[(k, i)]).collect();
            // The largest entry (the first of equal ones) turned real and positive.
            let big = (0..signals).fold(0, |best, k| if v[k].norm() > v[best].norm() { k } else { best });
            let phase = v[big] / c64::new(v[big].norm(), 0.0);
            let scale = lambda.sqrt();
            at_n.push(v.iter().map(|x| (*x * phase.conj()).conj() / c64::new(scale, 0.0)).collect());
        }
        responses.push(at_n);
    }
    // Step (c): g_i(lag) = N⁻¹ Σ_n G_i(ω_n) e^{jω_n lag} over all N samples,
    // the ones at −ω_n being conjugates (so each ω_n strictly between 0 and π
    // counts twice, by its real part; at 0 and π, where Φ is real, the real
    // part alone); lag = p − age in the window.
    let mut vectors = Mat::<f64>::zeros(window.len(), signals);
    for i in 0..signals {
        for lag in 0..=order {
            let mut tap = vec![0.0; signals];
            for (n, &omega) in omegas.iter().enumerate() {
                let rotation = c64::new((omega * lag as f64).cos(), (omega * lag as f64).sin());
                let paired = n != 0 && 2 * n != points;
                for (t, g) in tap.iter_mut().zip(&responses[n][i]) {
                    *t += if paired { 2.0 } else { 1.0 } * (*g * rotation).re;
                }
            }
            let age = order - lag;
            for (k, t) in tap.iter().enumerate() {
                let index = if k < no { window.output_index(age, k) } else { window.control_index(age, k - no) };
                vectors[(index, i)] = t / points as f64;
            }
        }
        let norm = (0..window.len()).map(|r| vectors[(r, i)] * vectors[(r, i)]).sum::<f64>().sqrt();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(invalid(
                "norm of a frequency-sampled check's p + 1 coefficients",
                norm,
                "positive and finite (use N = p + 1 points: with more, the causal part of the inverse DFT can vanish)",
            ));
        }
        for r in 0..window.len() {
            vectors[(r, i)] /= norm;
        }
    }
    let mut checks: Vec<ParityCheck> = (0..signals)
        .map(|i| {
            let mut check = column_check(vectors.as_ref(), i, 0.0, window);
            check.metric = quadratic(&check.coefficients, c0, &check.coefficients);
            check
        })
        .collect();
    checks.sort_by(|a, b| a.metric.total_cmp(&b.metric));
    Ok(checks)
}

/// Σ_ℓ p_ℓ Φ_zℓ(ω) at each ω (eq. (A-2-78)), an unstable model named by index.
fn average_spectrum(
    ensemble: &Ensemble,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
    omegas: &[f64],
    signals: usize,
) -> Result<Vec<Mat<c64>>, ParityError> {
    let per_model = ensemble.per_model(|model| {
        require_schur_stable("model A", model.a())?;
        Ok(output_spectrum(&signal_system(model, noise, weighting)?, omegas)?)
    })?;
    let mut average = vec![Mat::<c64>::zeros(signals, signals); omegas.len()];
    for (weight, spectra) in &per_model {
        for (total, phi) in average.iter_mut().zip(spectra) {
            *total = Mat::from_fn(signals, signals, |r, c| total[(r, c)] + phi[(r, c)] * c64::new(*weight, 0.0));
        }
    }
    Ok(average)
}
