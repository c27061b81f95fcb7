//! The residual generator of a certification: a discrete state-space system
//! whose inputs are unit white noise channels followed by one fault channel
//! and whose single output is the residual,
//! `x⁺ = A x + B [w; f]`, `r = C x + D [w; f]`, optionally inside an
//! uncertain interconnection Δ ⋆ M (the convention of Hu & Seiler's
//! worst-case false alarm analysis, with the fault channel added last).
//!
//! Frames are numbered 1..=N as in Hu & Seiler 2015; at frame 1 the state is
//! at its stationary distribution with no fault (the system has been running),
//! so the noise part of r is a zero-mean stationary Gaussian process.  A
//! failure at frame k adds the deterministic fault response from frame k on
//! (superposition: Wheeler et al. 2011), which depends only on the frames
//! since the failure.

use crate::error::{CertifyError, require};
use fdcert_linsys::faer::{Mat, MatRef};
use fdcert_linsys::{
    FaultSignal, LinsysError, StateSpace, UncertainSystem, autocovariances, require_schur_stable, upper_lft,
};
use serde::Serialize;

/// Checks a fault signal for the residual's one fault channel: one input,
/// finite parameters (its biases, slopes or samples).
pub(crate) fn check_fault(fault: &FaultSignal) -> Result<(), CertifyError> {
    let name = match fault {
        FaultSignal::Bias(_) => "fault.size",
        FaultSignal::Ramp(_) => "fault.slope",
        FaultSignal::Samples(_) => "fault.samples",
    };
    require(fault.dim() == 1, "fault inputs", fault.dim() as f64, "one (the residual's fault channel)")?;
    match fault.first_non_finite() {
        Some(v) => require(false, name, v, "finite"),
        None => Ok(()),
    }
}

/// How the noise part of the residual is structured: it decides which method
/// gives the FDI metrics exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResidualClass {
    /// Independent frames: every Markov parameter C A^l B_w is zero, so the
    /// noise reaches r only through D_w (Hu & Seiler 2015 eq. (28)).
    Independent,
    /// First order: one state with |A| <= 0.999 and no direct noise
    /// feedthrough (D_w = 0), so r is a Gauss-Markov AR(1) process.
    FirstOrder,
    /// Anything else: the metrics are bounded.
    General,
}

/// A residual generator at one value of the uncertainty (or without any).
#[derive(Debug, Clone)]
pub struct Residual {
    sys: StateSpace,
}

fn columns(m: MatRef<'_, f64>, start: usize, count: usize) -> Mat<f64> {
    m.subcols(start, count).to_owned()
}

impl Residual {
    /// Checks the shape (one output; at least one noise input and the fault
    /// input last) and Schur stability (the stationary start needs it).
    ///
    /// # Errors
    /// [`CertifyError::System`] for a wrong shape or an unstable A.
    ///
    /// [ref: support]
    pub fn new(sys: StateSpace) -> Result<Self, CertifyError> {
        if sys.n_outputs() != 1 {
            return Err(LinsysError::Signals(format!(
                "the residual generator has {} outputs; it must have exactly one, the residual",
                sys.n_outputs()
            ))
            .into());
        }
        if sys.n_inputs() < 2 {
            return Err(LinsysError::Signals(format!(
                "the residual generator has {} input(s); it needs at least one unit white noise input followed by the fault input",
                sys.n_inputs()
            ))
            .into());
        }
        require_schur_stable("residual A", sys.a())?;
        Ok(Residual { sys })
    }

    /// The system, noise inputs first and the fault input last.
    ///
    /// [ref: support]
    pub fn system(&self) -> &StateSpace {
        &self.sys
    }

    fn noise_inputs(&self) -> usize {
        self.sys.n_inputs() - 1
    }

    /// The noise part alone, w → r.
    fn noise_system(&self) -> StateSpace {
        let m = self.noise_inputs();
        let s = &self.sys;
        StateSpace::new(s.a(), columns(s.b(), 0, m).as_ref(), s.c(), columns(s.d(), 0, m).as_ref(), s.dt())
            .expect("a column selection of a valid system")
    }

    /// The class of the noise part (see [`ResidualClass`]): exact zero tests on
    /// the Markov parameters, so a class is never assumed from rounding.
    ///
    /// [ref: beyond]
    pub fn class(&self) -> ResidualClass {
        let m = self.noise_inputs();
        let (a, c) = (self.sys.a(), self.sys.c());
        let b_w = columns(self.sys.b(), 0, m);
        let mut markov = c.to_owned();
        let mut independent = true;
        for _ in 0..a.nrows() {
            let h = &markov * &b_w;
            if (0..m).any(|j| h[(0, j)] != 0.0) {
                independent = false;
                break;
            }
            markov = &markov * a;
        }
        if independent {
            return ResidualClass::Independent;
        }
        let d_w_zero = (0..m).all(|j| self.sys.d()[(0, j)] == 0.0);
        // The first-order method's domain is |ρ| <= 0.999; beyond it the bounds apply.
        if a.nrows() == 1 && d_w_zero && a[(0, 0)].abs() <= 0.999 {
            ResidualClass::FirstOrder
        } else {
            ResidualClass::General
        }
    }

    /// β_l = E[r_j r_{j+l}] of the stationary noise part, l = 0..=max_lag.
    ///
    /// # Errors
    /// [`CertifyError::System`] if the covariances overflow.
    ///
    /// [ref: seed001 eq. (6)]
    pub fn autocovariances(&self, max_lag: usize) -> Result<Vec<f64>, CertifyError> {
        Ok(autocovariances(&self.noise_system(), max_lag)?.into_iter().map(|b| b[(0, 0)]).collect())
    }

    /// β_0 … β_L (L >= `min_lags`) of the noise part and a bound on every
    /// later correlation ([`autocovariances_with_tail`]).
    ///
    /// # Errors
    /// Those of [`Residual::autocovariances`].
    ///
    /// [ref: beyond]
    pub fn autocovariances_with_tail(
        &self,
        min_lags: usize,
        frames: u64,
    ) -> Result<(Vec<f64>, Option<f64>), CertifyError> {
        Ok(autocovariances_with_tail(&self.noise_system(), min_lags, frames)?)
    }

    /// The residual's mean in the `frames` frames from the failure on: the
    /// response of r to the fault channel from the zero state (superposition
    /// on the stationary noise part).
    ///
    /// # Errors
    /// A signal of more than one input, or with a parameter that is not finite.
    ///
    /// [ref: beyond]
    pub fn fault_means(&self, fault: &FaultSignal, frames: usize) -> Result<Vec<f64>, CertifyError> {
        check_fault(fault)?;
        let s = &self.sys;
        let f_col = s.n_inputs() - 1;
        let n = s.n_states();
        let mut x = vec![0.0; n];
        let mut out = Vec::with_capacity(frames);
        for i in 0..frames {
            let f = fault.component(i, 0);
            let r: f64 = (0..n).map(|j| s.c()[(0, j)] * x[j]).sum::<f64>() + s.d()[(0, f_col)] * f;
            out.push(r);
            x = (0..n)
                .map(|row| (0..n).map(|j| s.a()[(row, j)] * x[j]).sum::<f64>() + s.b()[(row, f_col)] * f)
                .collect();
        }
        Ok(out)
    }
}

/// β_0 … β_L (L >= `min_lags`) of the stationary output of `noise` (white
/// unit noise inputs, one output) and a bound on every later correlation,
/// `sup_{d > L} |β_d|/β_0`: the lags are extended (to at most
/// [`MAX_TAIL_LAGS`] and 2e7 / n² of them) until the bound is at most
/// [`TAIL_TARGET`] or L reaches `frames + min_lags` (no metric of a window of
/// `frames` frames needs more).  The bound is `‖C‖_F M ‖A^L g‖_2 / β_0`
/// (β_d = C A^(d-1) g, g = A X Cᵀ + B Dᵀ), with `M = max(1, max_{r<J}
/// ‖A^r‖_F) >= sup_k ‖A^k‖_2`, J the first power with ‖A^J‖_F <= 1/2; `None`
/// where that needs more than 4096 powers or 64 states, or X cannot be formed.
///
/// # Errors
/// Those of [`fdcert_linsys::autocovariances`].
///
/// [ref: beyond]
pub fn autocovariances_with_tail(
    noise: &StateSpace,
    min_lags: usize,
    frames: u64,
) -> Result<(Vec<f64>, Option<f64>), LinsysError> {
    let mut beta: Vec<f64> = autocovariances(noise, min_lags)?.into_iter().map(|b| b[(0, 0)]).collect();
    let n = noise.n_states();
    let power_bound = match power_norm_bound(noise.a()) {
        Some(m) if n <= 64 => m,
        _ => return Ok((beta, None)),
    };
    let Ok(x) = fdcert_linsys::dlyap(noise.a(), (noise.b() * noise.b().transpose()).as_ref()) else {
        return Ok((beta, None));
    };
    let (a, c) = (noise.a(), noise.c());
    let g = a * &x * c.transpose() + noise.b() * noise.d().transpose();
    let c_norm = c.norm_l2();
    // v = A^(d-1) g for the next lag d.
    let mut v: Vec<f64> = (0..n).map(|i| g[(i, 0)]).collect();
    for _ in 1..beta.len() {
        v = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * v[j]).sum()).collect();
    }
    let most = MAX_TAIL_LAGS.min(2e7 as usize / (n * n).max(1)).max(min_lags);
    let beta0 = beta[0];
    let tail = |v: &[f64]| c_norm * power_bound * v.iter().map(|x| x * x).sum::<f64>().sqrt() / beta0 * TAIL_MARGIN;
    let needed = frames.saturating_add(min_lags as u64);
    while tail(&v) > TAIL_TARGET && (beta.len() as u64) < needed && beta.len() <= most {
        beta.push((0..n).map(|j| c[(0, j)] * v[j]).sum());
        v = (0..n).map(|i| (0..n).map(|j| a[(i, j)] * v[j]).sum()).collect();
    }
    let bound = tail(&v);
    Ok((beta, (bound < 1.0).then_some(bound)))
}

/// The correlation bound at which [`autocovariances_with_tail`] stops adding lags.
pub const TAIL_TARGET: f64 = 1e-4;
/// The most lags [`autocovariances_with_tail`] adds.
pub const MAX_TAIL_LAGS: usize = 100_000;
/// The tail bound is raised by this factor for the rounding of the norms it is formed from.
const TAIL_MARGIN: f64 = 1.0 + 1e-6;

/// `max(1, max_{1<=r<J} ‖A^r‖_F)`, J the first power with ‖A^J‖_F <= 1/2: a
/// bound on every ‖A^k‖_2 (k = qJ + r gives ‖A^k‖ <= ‖A^J‖^q ‖A^r‖); `None`
/// if no power up to 4096 is that small.
fn power_norm_bound(a: MatRef<'_, f64>) -> Option<f64> {
    let mut power = a.to_owned();
    let mut bound = 1.0f64;
    for _ in 0..4096 {
        let norm = power.norm_l2();
        if norm <= 0.5 {
            return Some(bound);
        }
        bound = bound.max(norm);
        power = a * &power;
    }
    None
}

/// The longest window of [`ResidualModel::with_window_mean`], frames.
pub const MAX_WINDOW_MEAN: usize = 1000;

/// The residual generator with its optional real uncertain parameters: M's
/// first inputs and outputs are the uncertainty channels (one per parameter,
/// Δ = diag(δ_i)), then the noise inputs, the fault input last; the residual
/// is M's last output.
#[derive(Debug, Clone)]
pub struct ResidualModel {
    m: StateSpace,
    ranges: Vec<(f64, f64)>,
}

impl ResidualModel {
    /// Checks the partition and the nominal residual (at Δ = 0 when 0 is in
    /// every range, else at the ranges' midpoints).
    ///
    /// # Errors
    /// Bad ranges, a wrong partition, an unstable residual.
    ///
    /// [ref: support]
    pub fn new(m: StateSpace, ranges: &[(f64, f64)]) -> Result<Self, CertifyError> {
        let model = ResidualModel { m, ranges: ranges.to_vec() };
        if !ranges.is_empty() {
            // The partition and the ranges, as the worst-case analysis checks them.
            model.noise_only()?;
        }
        model.at(&model.nominal_delta())?;
        fault_column_check(&model.m, ranges.len())?;
        Ok(model)
    }

    /// The windowed likelihood-ratio test as a threshold test: the model
    /// whose residual is the mean of the last `window` frames of this one's,
    /// b̂_k = (1/L) Σ_{i<L} r_{k−i} (the generalised likelihood-ratio statistic
    /// for a constant shift of unknown size in the window, as in
    /// fdcert-faultchain's `DecisionRule::WindowedLikelihoodRatio`).  The
    /// delay line of L − 1 frames is part of the state, so the residual is
    /// correlated for L > 1 and every method of the metrics applies to b̂
    /// unchanged; the uncertainty channels are kept.
    ///
    /// # Errors
    /// `decision.window` of 0 or above 1000 frames.
    ///
    /// # Examples
    /// ```
    /// use fdcert_certify::ResidualModel;
    /// use fdcert_linsys::{StateSpace, faer::mat};
    /// // r = 2 n + f, averaged over 4 frames: σ halves.
    /// let r = StateSpace::gain(mat![[2.0, 1.0]].as_ref(), 0.01).unwrap();
    /// let model = ResidualModel::new(r, &[]).unwrap().with_window_mean(4).unwrap();
    /// let beta = model.at(&[]).unwrap().autocovariances(0).unwrap();
    /// assert!((beta[0] - 1.0).abs() < 1e-15);
    /// ```
    ///
    /// [ref: beyond]
    pub fn with_window_mean(&self, window: usize) -> Result<Self, CertifyError> {
        if window == 0 || window > MAX_WINDOW_MEAN {
            return Err(CertifyError::InvalidParameter {
                name: "decision.window",
                value: window as f64,
                expected: "between 1 and 1000 frames",
            });
        }
        let weights = vec![1.0 / window as f64; window];
        ResidualModel::new(self.m.with_output_window(self.m.n_outputs() - 1, &weights)?, &self.ranges)
    }

    /// The interconnection M (without uncertainty: the residual generator itself).
    ///
    /// [ref: support]
    pub fn m(&self) -> &StateSpace {
        &self.m
    }

    /// The real uncertain parameters' ranges (empty without uncertainty).
    ///
    /// [ref: support]
    pub fn ranges(&self) -> &[(f64, f64)] {
        &self.ranges
    }

    /// Δ = 0 where every range contains it, otherwise each range's midpoint.
    ///
    /// [ref: support]
    pub fn nominal_delta(&self) -> Vec<f64> {
        self.ranges.iter().map(|&(lo, hi)| if lo <= 0.0 && 0.0 <= hi { 0.0 } else { 0.5 * (lo + hi) }).collect()
    }

    /// The residual generator at Δ (seed 001 eq. (3), the fault channel kept).
    ///
    /// # Errors
    /// A Δ outside its range, an ill-posed or unstable interconnection.
    ///
    /// [ref: seed001 eq. (3)]
    pub fn at(&self, delta: &[f64]) -> Result<Residual, CertifyError> {
        if self.ranges.is_empty() {
            return Residual::new(self.m.clone());
        }
        // The ranges are checked by the noise-only system.
        self.noise_only()?.at(delta)?;
        Residual::new(upper_lft(&self.m, delta)?)
    }

    /// The uncertain noise-to-residual system Δ ⋆ M without the fault channel,
    /// for the worst-case false alarm analysis; `None` without uncertainty.
    ///
    /// [ref: seed001 eq. (3)]
    pub fn uncertain_noise(&self) -> Option<UncertainSystem> {
        if self.ranges.is_empty() { None } else { self.noise_only().ok() }
    }

    fn noise_only(&self) -> Result<UncertainSystem, CertifyError> {
        let s = &self.m;
        let inputs = s.n_inputs() - 1;
        let noise = StateSpace::new(
            s.a(),
            columns(s.b(), 0, inputs).as_ref(),
            s.c(),
            columns(s.d(), 0, inputs).as_ref(),
            s.dt(),
        )?;
        Ok(UncertainSystem::new(noise, &self.ranges)?)
    }
}

/// The fault input must exist beside the uncertainty channels and at least one noise input.
fn fault_column_check(m: &StateSpace, channels: usize) -> Result<(), CertifyError> {
    if m.n_inputs() < channels + 2 {
        return Err(LinsysError::Signals(format!(
            "the residual generator has {} inputs: {channels} uncertainty channel(s), at least one noise input and the fault input need {}",
            m.n_inputs(),
            channels + 2
        ))
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fdcert_linsys::faer::mat;

    fn sys(a: f64, b: [f64; 2], c: f64, d: [f64; 2]) -> StateSpace {
        StateSpace::new(
            mat![[a]].as_ref(),
            mat![[b[0], b[1]]].as_ref(),
            mat![[c]].as_ref(),
            mat![[d[0], d[1]]].as_ref(),
            0.01,
        )
        .unwrap()
    }

    #[test]
    fn classes_follow_the_structure() {
        assert_eq!(Residual::new(sys(0.0, [0.0, 0.0], 0.0, [2.0, 1.0])).unwrap().class(), ResidualClass::Independent);
        assert_eq!(Residual::new(sys(0.9, [0.3, 0.0], 1.0, [0.0, 1.0])).unwrap().class(), ResidualClass::FirstOrder);
        assert_eq!(Residual::new(sys(0.9, [0.3, 0.0], 1.0, [0.5, 1.0])).unwrap().class(), ResidualClass::General);
    }

    #[test]
    fn fault_means_are_the_fault_response() {
        // r = x + f, x⁺ = 0.5 x + f: bias 2 gives 2, 2 + 2, 2 + 2 + 1, …
        let r = Residual::new(sys(0.5, [1.0, 1.0], 1.0, [0.0, 1.0])).unwrap();
        let m = r.fault_means(&FaultSignal::Bias(vec![2.0]), 4).unwrap();
        assert_eq!(m, vec![2.0, 4.0, 5.0, 5.5]);
        let ramp = r.fault_means(&FaultSignal::Ramp(vec![1.0]), 3).unwrap();
        assert_eq!(ramp, vec![1.0, 3.0, 5.5]);
    }

    #[test]
    fn bad_shapes_are_named() {
        let two_out = StateSpace::new(
            mat![[0.5]].as_ref(),
            mat![[1.0, 0.0]].as_ref(),
            mat![[1.0], [1.0]].as_ref(),
            mat![[0.0, 0.0], [0.0, 0.0]].as_ref(),
            0.01,
        )
        .unwrap();
        let e = Residual::new(two_out).unwrap_err();
        assert!(e.to_string().contains("exactly one"), "{e}");
        let unstable = sys(1.0, [1.0, 0.0], 1.0, [0.0, 1.0]);
        assert!(matches!(Residual::new(unstable), Err(CertifyError::System(LinsysError::NotStable { .. }))));
    }
}
