//! The frequency-domain form of the robust-residual criterion (seed 003
//! Appendix A, eqs. (A-2-72)-(A-2-76)): a parity check is a moving-average
//! filter μ(z) = Gᵀ(z) z(z) of the window's signals z = [y; u], so its
//! variance under model ℓ is (2π)⁻¹ ∫ G*(e^{jω}) Φ_zℓ(ω) G(e^{jω}) dω, and
//! the criterion J of eq. (A-2-73) is its ensemble average.  By Parseval
//! this equals wᵀ ACF w, the time-domain metric fdcert's designs minimise
//! (eq. (A-2-49)).  This module evaluates the criterion from the spectrum, a
//! second route to the same number, also for checks on frequency-weighted
//! outputs (eq. (A-2-80)); the report's frequency-sampled design is in
//! [`crate::frequency_sampled_checks`].

use crate::ensemble::Ensemble;
use crate::error::{ParityError, invalid, require_len};
use crate::redundancy::ParityCheck;
use crate::statistics::Noise;
use crate::weighting::{OutputWeighting, signal_system};
use fdcert_linsys::faer::c64;
use fdcert_linsys::output_spectrum;

/// The quadrature stops when doubling the points changes the value by less
/// than this, relative.
const QUADRATURE_TOL: f64 = 1e-13;

/// The most frequency points the quadrature uses.
pub const MAX_SPECTRAL_POINTS: usize = 1 << 16;

/// (2π)⁻¹ ∫ Gᵀ(e^{jω}) Φ_zℓ(ω) conj(G(e^{jω})) dω for each model ℓ of the
/// ensemble, averaged with the weights p_ℓ (eqs. (A-2-73)-(A-2-76)), where
/// G(e^{jω}) = Σ_{age} g_age e^{−jω(p − age)} collects the check's
/// coefficients of y and u at each age of its window and Φ_zℓ = T Tᴴ is
/// the spectrum of z = [y; u] (the report's G*ΦG with its G the conjugate
/// of this one).  With a `weighting` W the check acts on ẑ = [W y; u] and
/// Φ_zℓ is the weighted spectrum, W Φ_y W* in the y block (eq. (A-2-80)).
/// The periodic
/// trapezoid rule on N equally spaced frequencies, N doubled from 64 until
/// the value moves by less than 1e-13 of (2π)⁻¹ ∫ ‖G‖² tr Φ dω (a bound on
/// it that does not vanish with it); it converges like ρ^N for the models'
/// spectral radius ρ.
///
/// # Accuracy
/// The quadrature stops at 1e-13 of (2π)⁻¹ ∫ ‖G‖² tr Φ dω; a property test
/// finds the result equal to wᵀ ACF w (the time-domain value, eq. (C-8))
/// within 1e-10 relative (the asserted tolerance) on random stable
/// two-model ensembles with spectral radius below 0.9, and the hand cases
/// to 1e-12; with a random diagonal first-order weighting it equals
/// [`crate::weighted_acf`]'s wᵀ ACF w within 1e-10 relative
/// (tests/frequency_design.rs).
///
/// # Errors
/// A check over other signals than the models', Q or R of the wrong size;
/// an unstable model (named by index) or a pole on the unit circle; no convergence within
/// [`MAX_SPECTRAL_POINTS`] points (a pole too close to the unit circle).
///
/// [ref: seed003 eqs. (A-2-72)-(A-2-76); seed003 eq. (A-2-80)]
pub fn spectral_residual_variance(
    ensemble: &Ensemble,
    noise: &Noise,
    weighting: Option<&OutputWeighting>,
    check: &ParityCheck,
) -> Result<f64, ParityError> {
    let w = &check.window;
    let (_, nc, no) = ensemble.dims();
    require_len("check outputs", no, w.outputs)?;
    require_len("check controls", nc, w.controls)?;
    require_len("check coefficients", w.len(), check.coefficients.len())?;
    // Coefficient of z(k − lag) = [y; u](k − lag): the window's age p − lag.
    let taps: Vec<Vec<f64>> = (0..=w.order)
        .map(|lag| {
            let age = w.order - lag;
            (0..no)
                .map(|j| check.coefficients[w.output_index(age, j)])
                .chain((0..nc).map(|j| check.coefficients[w.control_index(age, j)]))
                .collect()
        })
        .collect();
    let per_model = ensemble.per_model(|model| {
        fdcert_linsys::require_schur_stable("model A", model.a())?;
        let system = signal_system(model, noise, weighting)?;
        // The value, and the size it is resolved against: (2π)⁻¹ ∫ ‖G‖² tr Φ dω,
        // which bounds it and is not lost to cancellation when it is zero.
        let value_at = |points: usize| -> Result<(f64, f64), ParityError> {
            let omegas: Vec<f64> = (0..points).map(|k| 2.0 * std::f64::consts::PI * k as f64 / points as f64).collect();
            let spectra = output_spectrum(&system, &omegas)?;
            let (mut sum, mut size) = (0.0, 0.0);
            for (omega, phi) in omegas.iter().zip(&spectra) {
                let g: Vec<c64> = (0..no + nc)
                    .map(|i| {
                        taps.iter().enumerate().fold(c64::new(0.0, 0.0), |acc, (lag, tap)| {
                            acc + c64::new(tap[i], 0.0)
                                * c64::new((-omega * lag as f64).cos(), (-omega * lag as f64).sin())
                        })
                    })
                    .collect();
                let quadratic: c64 = (0..g.len())
                    .flat_map(|i| (0..g.len()).map(move |j| (i, j)))
                    .fold(c64::new(0.0, 0.0), |acc, (i, j)| acc + g[i] * phi[(i, j)] * g[j].conj());
                sum += quadratic.re;
                let trace: f64 = (0..g.len()).map(|i| phi[(i, i)].re).sum();
                size += g.iter().map(|x| x.norm_sqr()).sum::<f64>() * trace;
            }
            Ok((sum / points as f64, size / points as f64))
        };
        let (mut points, (mut value, _)) = (64, value_at(64)?);
        loop {
            if points >= MAX_SPECTRAL_POINTS {
                return Err(invalid(
                    "spectral quadrature points",
                    points as f64,
                    "enough for 1e-13 (a pole nearer the unit circle)",
                ));
            }
            points *= 2;
            let (next, size) = value_at(points)?;
            let converged = (next - value).abs() <= QUADRATURE_TOL * size.max(f64::MIN_POSITIVE);
            value = next;
            if converged {
                break;
            }
        }
        Ok(value)
    })?;
    Ok(per_model.iter().map(|(weight, value)| weight * value).sum())
}
