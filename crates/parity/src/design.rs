//! Program DESIGN (seed 003 Appendix C.1, eqs. (C-3)-(C-11)): parity checks
//! of orders 0..=NPMAX from an ensemble, by robust residual or robust
//! detection, on the null-space or ACF C₀, with their signal-to-noise ratios.

use crate::ensemble::Ensemble;
use crate::entropy::{EntropyOptions, MinimumEntropy, minimum_entropy_parity};
use crate::error::{ParityError, invalid};
use crate::frequency_design::sampled_checks;
use crate::linalg::{quadratic, symmetric_eigen};
use crate::redundancy::{
    GramMethod, ParityCheck, column_check, gram, gram_eigenvalues, model_grams, robust_detection, robust_residual,
    signal_to_noise_of,
};
use crate::statistics::{Noise, acf};
use crate::weighting::{OutputWeighting, weighted_acf};
use crate::window::Window;
use fdcert_linsys::faer::{Mat, MatRef};

/// How the checks are chosen from C₀.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckMethod {
    /// The eigenvectors of C₀ with the smallest eigenvalues (RD_FLAG = F, eq. (4-9)).
    RobustResidual,
    /// One check per sensor and order, w ∝ C₀⁻¹ b_j (RD_FLAG = T, eqs. (C-9)-(C-10)).
    RobustDetection,
    /// The `checks` relations G of the highest order that minimise the
    /// average entropy Σ p_ℓ H_ℓ(G) over the models (eqs. (A-2-31)-(A-2-34),
    /// [`minimum_entropy_parity`]); the highest order's window contains every
    /// lower order's, so `all_orders` does not apply.  G is rotated so that
    /// Gᵀ C₀ G is diagonal, each column a check with metric wᵀ C₀ w.  It needs
    /// the ACF C₀ (noise makes every Ĉ_ℓ positive definite).
    MinimumEntropy,
    /// The report's frequency-sampled design (the steps after eq. (A-2-78),
    /// [`crate::frequency_sampled_checks`]) at each order, on `points` frequencies
    /// (p + 1 when `None`), pooled and ranked by wᵀ ACF w like the robust
    /// residual; it needs the ACF C₀.
    FrequencySampled {
        /// N, at least p + 1 for every order designed.
        points: Option<usize>,
    },
}

/// DESIGN's settings (Fig. C-2), the ensemble aside.
#[derive(Debug, Clone)]
pub struct DesignOptions {
    /// NPMAX.
    pub max_order: usize,
    /// NP_ALL: orders 0..=NPMAX pooled (true) or NPMAX only.
    pub all_orders: bool,
    /// N_PAR_CHECK: robust residual keeps the smallest metrics over the pooled
    /// orders; robust detection the lowest orders, sensor by sensor.
    pub checks: usize,
    /// ACF_FLAG: which C₀.
    pub gram: GramMethod,
    /// RD_FLAG.
    pub method: CheckMethod,
    /// Q and R (white controls and sensor noise) for the ACF.
    pub noise: Noise,
    /// BFM: the design bias size of each sensor (scaled units), for S/N.
    pub bias_sizes: Vec<f64>,
    /// W(z) of eq. (A-2-79): the checks act on ŷ = W y and u, their ACF is
    /// [`weighted_acf`], a sensor bias is W(1) e_j in ŷ for S/N.  Robust
    /// residual and frequency-sampled designs on the ACF only.
    pub weighting: Option<OutputWeighting>,
}

/// One designed check with DESIGN's secondary output.
#[derive(Debug, Clone)]
pub struct DesignedCheck {
    /// The check (order, metric, coefficients).
    pub check: ParityCheck,
    /// √(wᵀ ACF w): the residual standard deviation under no failure.
    pub residual_std: f64,
    /// c_j = wᵀ b_j for each sensor (eq. (C-14a)), the bias through W(1) when weighted.
    pub sensitivities: Vec<f64>,
    /// S/N_j (eq. (C-11)).
    pub signal_to_noise: Vec<f64>,
}

/// Per-order facts about C₀.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderSummary {
    /// p.
    pub order: usize,
    /// tr C₀ (DESIGN's secondary output).
    pub trace: f64,
    /// Eigenvalues of C₀, ascending.
    pub eigenvalues: Vec<f64>,
}

/// DESIGN's result.
#[derive(Debug, Clone)]
pub struct Design {
    /// The checks, in DESIGN's order.
    pub checks: Vec<DesignedCheck>,
    /// One summary per order used.
    pub orders: Vec<OrderSummary>,
    /// The descent's result, for [`CheckMethod::MinimumEntropy`].
    pub entropy: Option<MinimumEntropy>,
}

/// The highest parity order [`design`] accepts.
pub const MAX_ORDER: usize = 20;

/// Runs DESIGN on `ensemble`.
///
/// # Errors
/// `checks` = 0 or more than the pooled orders offer ([`ParityError::TooManyChecks`]),
/// bias sizes not one per sensor, a singular C₀ (robust detection), or an
/// unstable model (the ACF needs stationary statistics), named by index; a
/// frequency-sampled design or a weighting with the null-space C₀, a
/// weighting with robust detection or minimum entropy
/// ([`ParityError::Unsupported`]).
///
/// [ref: seed003 Appendix C.1]
pub fn design(ensemble: &Ensemble, options: &DesignOptions) -> Result<Design, ParityError> {
    let (_, nc, no) = ensemble.dims();
    if options.checks == 0 {
        return Err(invalid("number of parity checks", 0.0, "at least 1"));
    }
    if options.max_order > MAX_ORDER {
        return Err(invalid(
            "max_order",
            options.max_order as f64,
            "at most 20 (a window of (p+1)(outputs+inputs) signals: its Gram matrices grow as p², their \
             decompositions as p³)",
        ));
    }
    if options.method == CheckMethod::MinimumEntropy && options.gram == GramMethod::NullSpace {
        return Err(ParityError::Unsupported(
            "design.method = minimum-entropy needs gram = acf: each model's null-space C₀ is singular on its own \
             parity relations, so the average entropy is unbounded below there",
        ));
    }
    let frequency_sampled = matches!(options.method, CheckMethod::FrequencySampled { .. });
    if frequency_sampled && options.gram == GramMethod::NullSpace {
        return Err(ParityError::Unsupported(
            "design.method = frequency-sampled needs gram = acf: it samples the spectrum of the noisy signals, \
             which the null-space C₀ has none of",
        ));
    }
    let weighting = options.weighting.as_ref();
    if weighting.is_some()
        && !(options.gram == GramMethod::Acf && (frequency_sampled || options.method == CheckMethod::RobustResidual))
    {
        return Err(ParityError::Unsupported(
            "design.weighting needs gram = acf and method = robust-residual or frequency-sampled: the weighted \
             outputs are known by their second moments only",
        ));
    }
    if let Some(&b) = options.bias_sizes.iter().find(|b| !(b.is_finite() && **b > 0.0)) {
        return Err(invalid("bias size", b, "positive and finite"));
    }
    let pooled = options.all_orders && options.method != CheckMethod::MinimumEntropy;
    let orders: Vec<usize> = if pooled { (0..=options.max_order).collect() } else { vec![options.max_order] };
    let mut entropy = None;
    let mut candidates: Vec<(ParityCheck, Window)> = Vec::new();
    let mut summaries = Vec::new();
    let mut acfs = Vec::new();
    for &p in &orders {
        let window = Window::new(p, no, nc);
        let c0 = match weighting {
            Some(_) => weighted_acf(ensemble, &options.noise, weighting, &window)?,
            None => gram(ensemble, p, options.gram, &options.noise)?,
        };
        let eigenvalues = gram_eigenvalues(c0.as_ref(), &window)?;
        summaries.push(OrderSummary { order: p, trace: (0..c0.nrows()).map(|i| c0[(i, i)]).sum(), eigenvalues });
        match options.method {
            CheckMethod::RobustResidual => {
                for check in robust_residual(c0.as_ref(), &window, window.len())? {
                    candidates.push((check, window));
                }
            }
            CheckMethod::RobustDetection => {
                for j in 0..no {
                    candidates.push((robust_detection(c0.as_ref(), &window, j)?, window));
                }
            }
            CheckMethod::MinimumEntropy => {
                let covariances = model_grams(ensemble, p, options.gram, &options.noise)?;
                let found = minimum_entropy_parity(&covariances, options.checks, &EntropyOptions::default())?;
                for check in diagonalised(&found.g, c0.as_ref(), &window)? {
                    candidates.push((check, window));
                }
                entropy = Some(found);
            }
            CheckMethod::FrequencySampled { points } => {
                let n = points.unwrap_or(p + 1);
                for check in sampled_checks(ensemble, &options.noise, weighting, &window, n, c0.as_ref())? {
                    candidates.push((check, window));
                }
            }
        }
        // The ACF for S/N and the residual's deviation: C₀ itself when C₀ is the ACF.
        acfs.push(match options.gram {
            GramMethod::Acf => c0,
            GramMethod::NullSpace => acf(ensemble, &options.noise, &window)?,
        });
    }
    if options.checks > candidates.len() {
        return Err(ParityError::TooManyChecks { requested: options.checks, available: candidates.len() });
    }
    if options.method == CheckMethod::RobustResidual || frequency_sampled {
        // Stable: equal metrics keep the lower order first.
        candidates.sort_by(|a, b| a.0.metric.total_cmp(&b.0.metric));
    }
    candidates.truncate(options.checks);
    let checks = candidates
        .into_iter()
        .map(|(check, window)| {
            let acf = &acfs[orders.iter().position(|&p| p == window.order).expect("order was designed")];
            let sensitivities = match weighting {
                Some(w) => w.bias_sensitivities(&check)?,
                None => check.bias_sensitivities()?,
            };
            let snr = signal_to_noise_of(&sensitivities, &check, acf.as_ref(), &options.bias_sizes)?;
            Ok(DesignedCheck {
                residual_std: quadratic(&check.coefficients, acf.as_ref(), &check.coefficients).sqrt(),
                sensitivities,
                signal_to_noise: snr,
                check,
            })
        })
        .collect::<Result<_, ParityError>>()?;
    Ok(Design { checks, orders: summaries, entropy })
}

/// The columns of G, its span rotated so that Gᵀ C₀ G is diagonal, ascending,
/// each as a check (metric wᵀ C₀ w, largest coefficient positive): the
/// entropy depends on the span only, so this picks one basis of it.
fn diagonalised(g: &Mat<f64>, c0: MatRef<'_, f64>, window: &Window) -> Result<Vec<ParityCheck>, ParityError> {
    let reduced = g.transpose() * c0 * g;
    let (values, vectors) = symmetric_eigen("Gᵀ C₀ G", reduced.as_ref())?;
    let rotated = g * &vectors;
    Ok(values.iter().enumerate().map(|(k, &metric)| column_check(rotated.as_ref(), k, metric, window)).collect())
}
