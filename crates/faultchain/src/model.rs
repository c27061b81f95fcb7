//! The detector under analysis: the combined plant + residual filter of
//! seed 000 eq. (11), the fault components that drive its fault input
//! (eq. (14)), and the threshold decisions δ_k(r) = I(|r| > ε_k).

use crate::error::FaultChainError;
use crate::failure::FailureLaw;
pub use fdcert_linsys::FaultSignal;
use fdcert_linsys::{Dynamics, faer::Mat};
use std::ops::Range;

/// Whether a failed component's fault signal is present at every step after
/// its failure.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Activity {
    /// Present at every step from the failure on (seed 000's fail-permanent faults).
    #[default]
    Permanent,
    /// Present at the failure step τ, then switching by its own two-state
    /// Markov chain: active → dormant with probability `p_off` per step,
    /// dormant → active with `p_on`.  While dormant the fault input is zero;
    /// λ(s − τ) keeps counting from τ.  The component stays failed (H_1)
    /// throughout; only [`crate::analyze_intermittent`] and
    /// [`crate::simulate_metrics`] accept it.
    Intermittent {
        /// P(active at s+1 | active at s) = 1 − p_off.
        p_off: f64,
        /// P(active at s+1 | dormant at s) = p_on.
        p_on: f64,
    },
}

impl Activity {
    fn check(self) -> Result<(), FaultChainError> {
        if let Activity::Intermittent { p_off, p_on } = self {
            for (name, p) in [("p_off", p_off), ("p_on", p_on)] {
                if !(0.0..=1.0).contains(&p) {
                    return Err(FaultChainError::InvalidParameter {
                        name,
                        value: p,
                        expected: "a probability in [0, 1]",
                    });
                }
            }
        }
        Ok(())
    }
}

/// One failing component: its failure-time law, fault signal and activity.
#[derive(Debug, Clone, PartialEq)]
pub struct FaultComponent {
    /// A name for tables.
    pub name: String,
    /// When it fails.
    pub law: FailureLaw,
    /// What it does to the fault inputs once failed.
    pub signal: FaultSignal,
    /// Whether that signal is present at every step after the failure.
    pub activity: Activity,
}

/// Refuses intermittent components in the analyses of fail-permanent ones.
///
/// # Errors
/// [`FaultChainError::Unsupported`] naming the first intermittent component.
pub(crate) fn require_permanent(components: &[FaultComponent]) -> Result<(), FaultChainError> {
    match components.iter().find(|c| c.activity != Activity::Permanent) {
        Some(c) => Err(FaultChainError::Unsupported(format!(
            "component {:?} is intermittent: analyse it with analyze_intermittent (threshold tests only)",
            c.name
        ))),
        None => Ok(()),
    }
}

/// ε_k of the decision δ_k(r) = I(|r| > ε_k).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Threshold {
    /// The same ε at every step.
    Constant(f64),
    /// ε_k for k = 0, 1, … (the last value is held beyond the end).
    Sequence(Vec<f64>),
}

impl Threshold {
    /// ε_k.
    ///
    /// [ref: support]
    pub fn at(&self, k: usize) -> f64 {
        match self {
            Threshold::Constant(e) => *e,
            Threshold::Sequence(v) => v[k.min(v.len() - 1)],
        }
    }

    pub(crate) fn check(&self) -> Result<(), FaultChainError> {
        let bad = |v: f64| !(v > 0.0 && v.is_finite());
        match self {
            Threshold::Constant(e) if bad(*e) => {
                Err(FaultChainError::InvalidParameter { name: "threshold", value: *e, expected: "positive and finite" })
            }
            Threshold::Sequence(v) if v.is_empty() => {
                Err(FaultChainError::Dimension { what: "threshold sequence", expected: 1, found: 0 })
            }
            Threshold::Sequence(v) => match v.iter().find(|&&e| bad(e)) {
                Some(&e) => Err(FaultChainError::InvalidParameter {
                    name: "threshold",
                    value: e,
                    expected: "positive and finite",
                }),
                None => Ok(()),
            },
            Threshold::Constant(_) => Ok(()),
        }
    }
}

/// The combined system of seed 000 eq. (11) with its input partition:
/// known inputs u (columns of `known_input`, k = 0..=horizon), unit-variance
/// white noise v, and the fault inputs f; one output, the residual r.
pub struct Detector<'a, D: Dynamics> {
    /// A_k, [B_u B_v B_f]_k, C_k, [D_u D_v D_f]_k.
    pub system: &'a D,
    /// Columns of B and D that are the known input u.
    pub known: Range<usize>,
    /// Columns that are the noise v ~ N(0, I).
    pub noise: Range<usize>,
    /// Columns that are the fault input f.
    pub fault: Range<usize>,
    /// E\[η_0\] (the state is known exactly at k = 0: P_0 = 0).
    pub x0: Vec<f64>,
    /// u_k, one column per step k = 0..=horizon.
    pub known_input: Mat<f64>,
}

impl<D: Dynamics> Detector<'_, D> {
    /// The last step k analysed (known_input has horizon + 1 columns).
    ///
    /// [ref: support]
    pub fn horizon(&self) -> usize {
        self.known_input.ncols().saturating_sub(1)
    }

    /// Checks shapes and the partition against the components and thresholds.
    ///
    /// # Errors
    /// A partition outside the inputs, overlapping ranges, a residual that is
    /// not scalar, a fault signal of the wrong size, a bad threshold.
    ///
    /// [ref: support]
    pub fn check(&self, components: &[FaultComponent], thresholds: &[Threshold]) -> Result<(), FaultChainError> {
        let m = self.system.n_inputs();
        for (what, r) in [("known inputs", &self.known), ("noise inputs", &self.noise), ("fault inputs", &self.fault)] {
            if r.start > r.end || r.end > m {
                return Err(FaultChainError::Dimension { what, expected: m, found: r.end });
            }
        }
        let mut cover = vec![0u8; m];
        for r in [&self.known, &self.noise, &self.fault] {
            for c in r.clone() {
                cover[c] += 1;
            }
        }
        if let Some(c) = cover.iter().position(|&n| n > 1) {
            return Err(FaultChainError::Dimension {
                what: "input partition (a column used twice)",
                expected: 1,
                found: c,
            });
        }
        if self.system.n_outputs() != 1 {
            return Err(FaultChainError::Dimension {
                what: "residual outputs",
                expected: 1,
                found: self.system.n_outputs(),
            });
        }
        if self.x0.len() != self.system.n_states() {
            return Err(FaultChainError::Dimension {
                what: "x0",
                expected: self.system.n_states(),
                found: self.x0.len(),
            });
        }
        if self.known_input.nrows() != self.known.len() || self.known_input.ncols() == 0 {
            return Err(FaultChainError::Dimension {
                what: "known_input rows",
                expected: self.known.len(),
                found: self.known_input.nrows(),
            });
        }
        if let Some(&v) = self.x0.iter().find(|v| !v.is_finite()) {
            return Err(FaultChainError::InvalidParameter { name: "x0", value: v, expected: "finite" });
        }
        for c in components {
            c.law.check()?;
            c.activity.check()?;
            let values: Vec<f64> = match &c.signal {
                FaultSignal::Bias(b) | FaultSignal::Ramp(b) => b.clone(),
                FaultSignal::Samples(v) => v.concat(),
            };
            if let Some(&v) = values.iter().find(|v| !v.is_finite()) {
                return Err(FaultChainError::InvalidParameter {
                    name: "fault signal (bias, ramp or sample)",
                    value: v,
                    expected: "finite",
                });
            }
            if let FaultSignal::Samples(v) = &c.signal
                && (v.is_empty() || v.iter().any(|x| x.len() != v[0].len()))
            {
                return Err(FaultChainError::Dimension {
                    what: "fault signal samples (non-empty, all the same length)",
                    expected: self.fault.len(),
                    found: v.first().map_or(0, Vec::len),
                });
            }
            if c.signal.dim() != self.fault.len() {
                return Err(FaultChainError::Dimension {
                    what: "fault signal entries",
                    expected: self.fault.len(),
                    found: c.signal.dim(),
                });
            }
        }
        if thresholds.is_empty() {
            return Err(FaultChainError::Dimension { what: "thresholds", expected: 1, found: 0 });
        }
        thresholds.iter().try_for_each(Threshold::check)
    }
}

/// The combined system of seed 000 eq. (11) from a plant (eq. (1): inputs
/// [u, v, f] in that order, outputs y) and a residual filter (eq. (2):
/// inputs [u, y], one output r): states (x, ξ), inputs [u, v, f], output r.
/// The plant's outputs are augmented with u, then put in series with the
/// filter, so the algebra is linsys's `series`.
///
/// # Errors
/// `known_inputs` larger than the plant's inputs, a filter whose inputs are
/// not known_inputs + the plant's outputs, or that has more than one output;
/// different sample times.
///
/// [ref: seed000 eqs. (1)-(2); seed000 eq. (11)]
pub fn combined_system(
    plant: &fdcert_linsys::StateSpace,
    filter: &fdcert_linsys::StateSpace,
    known_inputs: usize,
) -> Result<fdcert_linsys::StateSpace, FaultChainError> {
    let (m, ny) = (plant.n_inputs(), plant.n_outputs());
    if known_inputs > m {
        return Err(FaultChainError::Dimension { what: "known inputs of the plant", expected: m, found: known_inputs });
    }
    if filter.n_inputs() != known_inputs + ny {
        return Err(FaultChainError::Dimension {
            what: "filter inputs (known inputs, then the plant's outputs)",
            expected: known_inputs + ny,
            found: filter.n_inputs(),
        });
    }
    if filter.n_outputs() != 1 {
        return Err(FaultChainError::Dimension {
            what: "filter outputs (the residual)",
            expected: 1,
            found: filter.n_outputs(),
        });
    }
    let n = plant.n_states();
    let c = Mat::from_fn(
        known_inputs + ny,
        n,
        |i, j| if i < known_inputs { 0.0 } else { plant.c()[(i - known_inputs, j)] },
    );
    let d = Mat::from_fn(known_inputs + ny, m, |i, j| {
        if i < known_inputs { f64::from(u8::from(i == j)) } else { plant.d()[(i - known_inputs, j)] }
    });
    let augmented = fdcert_linsys::StateSpace::new(plant.a(), plant.b(), c.as_ref(), d.as_ref(), plant.dt())?;
    Ok(augmented.series(filter)?)
}
