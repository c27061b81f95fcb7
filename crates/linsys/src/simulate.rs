//! Simulation and mean/covariance propagation for LTI systems and for LTV
//! systems given as sequences of per-step matrices (seed 000 eqs. (11)-(13)):
//! x̄_{k+1} = A_k x̄_k + B_k u_k, P_{k+1} = A_k P_k A_kᵀ + B_{v,k} B_{v,k}ᵀ.

use crate::error::LinsysError;
use crate::matrix::check;
use crate::statespace::StateSpace;
use faer::{Mat, MatRef};
use std::ops::Range;

/// The matrices of one step of a (possibly time-varying) system.
#[derive(Debug, Clone, Copy)]
pub struct StepMatrices<'a> {
    /// A_k.
    pub a: MatRef<'a, f64>,
    /// B_k.
    pub b: MatRef<'a, f64>,
    /// C_k.
    pub c: MatRef<'a, f64>,
    /// D_k.
    pub d: MatRef<'a, f64>,
}

/// A discrete system whose matrices may depend on the step k.
pub trait Dynamics {
    /// n.
    ///
    /// [ref: support]
    fn n_states(&self) -> usize;
    /// m.
    ///
    /// [ref: support]
    fn n_inputs(&self) -> usize;
    /// p.
    ///
    /// [ref: support]
    fn n_outputs(&self) -> usize;
    /// The matrices at step k.
    ///
    /// # Errors
    /// [`LinsysError::BeyondHorizon`] past the last step of an LTV system.
    ///
    /// [ref: support]
    fn step(&self, k: usize) -> Result<StepMatrices<'_>, LinsysError>;
}

impl Dynamics for StateSpace {
    fn n_states(&self) -> usize {
        StateSpace::n_states(self)
    }
    fn n_inputs(&self) -> usize {
        StateSpace::n_inputs(self)
    }
    fn n_outputs(&self) -> usize {
        StateSpace::n_outputs(self)
    }
    fn step(&self, _k: usize) -> Result<StepMatrices<'_>, LinsysError> {
        Ok(StepMatrices { a: self.a(), b: self.b(), c: self.c(), d: self.d() })
    }
}

/// An LTV system: one (A_k, B_k, C_k, D_k) per step, all of the same sizes.
#[derive(Debug, Clone, PartialEq)]
pub struct LtvSystem {
    steps: Vec<[Mat<f64>; 4]>,
}

impl LtvSystem {
    /// Validates that every step has the sizes of the first.
    ///
    /// # Errors
    /// No steps, or a step whose matrix has another shape (named, with both shapes).
    ///
    /// [ref: support]
    pub fn new(steps: Vec<[Mat<f64>; 4]>) -> Result<Self, LinsysError> {
        let first = steps.first().ok_or(LinsysError::InvalidParameter {
            name: "number of steps",
            value: 0.0,
            expected: "at least 1",
        })?;
        let (n, m, p) = (first[0].nrows(), first[1].ncols(), first[2].nrows());
        for s in &steps {
            crate::matrix::check_square("A_k", s[0].as_ref())?;
            check("A_k", s[0].as_ref(), n, n)?;
            check("B_k", s[1].as_ref(), n, m)?;
            check("C_k", s[2].as_ref(), p, n)?;
            check("D_k", s[3].as_ref(), p, m)?;
        }
        Ok(LtvSystem { steps })
    }

    /// The number of steps T.
    ///
    /// [ref: support]
    pub fn horizon(&self) -> usize {
        self.steps.len()
    }
}

impl Dynamics for LtvSystem {
    fn n_states(&self) -> usize {
        self.steps[0][0].nrows()
    }
    fn n_inputs(&self) -> usize {
        self.steps[0][1].ncols()
    }
    fn n_outputs(&self) -> usize {
        self.steps[0][2].nrows()
    }
    fn step(&self, k: usize) -> Result<StepMatrices<'_>, LinsysError> {
        let s = self.steps.get(k).ok_or(LinsysError::BeyondHorizon { step: k, horizon: self.steps.len() })?;
        Ok(StepMatrices { a: s[0].as_ref(), b: s[1].as_ref(), c: s[2].as_ref(), d: s[3].as_ref() })
    }
}

/// An LTV system that is constant between switching steps: segment i's
/// (A, B, C, D) holds for steps k with starts\[i\] <= k < starts\[i+1\], the
/// last one for ever (a gain-scheduled or phase-dependent model).  Only the
/// segments are stored, so a long horizon costs nothing.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseSystem {
    starts: Vec<usize>,
    systems: Vec<StateSpace>,
}

impl PiecewiseSystem {
    /// Segments as (first step, system), the first at step 0, starts strictly
    /// increasing, every system of the first one's sizes and sample time.
    ///
    /// # Errors
    /// No segments, a first start other than 0, starts not increasing, or a
    /// system of other sizes or sample time (named by its position).
    ///
    /// [ref: support]
    pub fn new(segments: Vec<(usize, StateSpace)>) -> Result<Self, LinsysError> {
        let Some((first_start, first)) = segments.first() else {
            return Err(LinsysError::InvalidParameter {
                name: "number of segments",
                value: 0.0,
                expected: "at least 1",
            });
        };
        if *first_start != 0 {
            return Err(LinsysError::InvalidParameter {
                name: "first segment's start",
                value: *first_start as f64,
                expected: "0 (the system must be defined from step 0)",
            });
        }
        let sizes = (first.n_states(), first.n_inputs(), first.n_outputs());
        for (i, pair) in segments.windows(2).enumerate() {
            let (prev, next) = (&pair[0], &pair[1]);
            if next.0 <= prev.0 {
                return Err(LinsysError::InvalidParameter {
                    name: "segment start",
                    value: next.0 as f64,
                    expected: "above the previous segment's start",
                });
            }
            let s = &next.1;
            if (s.n_states(), s.n_inputs(), s.n_outputs()) != sizes || s.dt() != first.dt() {
                return Err(LinsysError::Signals(format!(
                    "segment {} has (states, inputs, outputs, dt) = ({}, {}, {}, {}), the first ({}, {}, {}, {})",
                    i + 2,
                    s.n_states(),
                    s.n_inputs(),
                    s.n_outputs(),
                    s.dt(),
                    sizes.0,
                    sizes.1,
                    sizes.2,
                    first.dt()
                )));
            }
        }
        let (starts, systems) = segments.into_iter().unzip();
        Ok(PiecewiseSystem { starts, systems })
    }
}

impl Dynamics for PiecewiseSystem {
    fn n_states(&self) -> usize {
        self.systems[0].n_states()
    }
    fn n_inputs(&self) -> usize {
        self.systems[0].n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.systems[0].n_outputs()
    }
    fn step(&self, k: usize) -> Result<StepMatrices<'_>, LinsysError> {
        let i = self.starts.partition_point(|&s| s <= k) - 1;
        self.systems[i].step(k)
    }
}

/// A deterministic trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// x_0 … x_T as columns (n × (T+1)).
    pub states: Mat<f64>,
    /// y_0 … y_{T-1} as columns (p × T).
    pub outputs: Mat<f64>,
}

/// Simulates x_{k+1} = A_k x_k + B_k u_k, y_k = C_k x_k + D_k u_k for the
/// input columns u_0 … u_{T-1} of `inputs` (m × T).
///
/// # Errors
/// Wrong sizes of `x0` or `inputs`, non-finite inputs, an LTV horizon shorter than T.
///
/// [ref: support]
pub fn simulate(sys: &impl Dynamics, x0: &[f64], inputs: MatRef<'_, f64>) -> Result<Trajectory, LinsysError> {
    let (n, m, p) = (sys.n_states(), sys.n_inputs(), sys.n_outputs());
    let t = inputs.ncols();
    check("inputs", inputs, m, t)?;
    check("x0", MatRef::from_column_major_slice(x0, x0.len(), 1), n, 1)?;
    let mut states = Mat::zeros(n, t + 1);
    let mut outputs = Mat::zeros(p, t);
    let mut x = Mat::from_fn(n, 1, |i, _| x0[i]);
    for i in 0..n {
        states[(i, 0)] = x0[i];
    }
    for k in 0..t {
        let s = sys.step(k)?;
        let u = inputs.subcols(k, 1);
        let y = s.c * &x + s.d * u;
        x = s.a * &x + s.b * u;
        for i in 0..p {
            outputs[(i, k)] = y[(i, 0)];
        }
        for i in 0..n {
            states[(i, k + 1)] = x[(i, 0)];
        }
    }
    Ok(Trajectory { states, outputs })
}

/// Means and covariances over time.
#[derive(Debug, Clone, PartialEq)]
pub struct Moments {
    /// x̄_0 … x̄_T as columns.
    pub state_mean: Mat<f64>,
    /// P_0 … P_T.
    pub state_cov: Vec<Mat<f64>>,
    /// ȳ_0 … ȳ_{T-1} as columns.
    pub output_mean: Mat<f64>,
    /// cov(y_0) … cov(y_{T-1}).
    pub output_cov: Vec<Mat<f64>>,
}

/// Propagates the mean and covariance of the state and output when the
/// inputs `noise` are independent unit-variance white noise (added to the
/// given input columns, which then are their means) and x_0 ~ (x0, p0):
/// x̄_{k+1} = A_k x̄_k + B_k ū_k, P_{k+1} = A_k P_k A_kᵀ + B_v B_vᵀ,
/// ȳ_k = C_k x̄_k + D_k ū_k, cov(y_k) = C_k P_k C_kᵀ + D_v D_vᵀ
/// (seed 000 eqs. (11)-(13)).
///
/// # Errors
/// Wrong sizes, an LTV horizon shorter than T, a noise range beyond the inputs.
///
/// [ref: seed000 eqs. (11)-(13)]
pub fn propagate_moments(
    sys: &impl Dynamics,
    x0: &[f64],
    p0: MatRef<'_, f64>,
    inputs: MatRef<'_, f64>,
    noise: Range<usize>,
) -> Result<Moments, LinsysError> {
    let n = sys.n_states();
    if noise.end > sys.n_inputs() || noise.start > noise.end {
        return Err(LinsysError::Signals(format!(
            "noise inputs {noise:?} are not within the {} inputs",
            sys.n_inputs()
        )));
    }
    check("P0", p0, n, n)?;
    let mean = simulate(sys, x0, inputs)?;
    let t = inputs.ncols();
    let mut state_cov = Vec::with_capacity(t + 1);
    let mut output_cov = Vec::with_capacity(t);
    let mut cov = p0.to_owned();
    for k in 0..t {
        let s = sys.step(k)?;
        let bv = s.b.subcols(noise.start, noise.len());
        let dv = s.d.subcols(noise.start, noise.len());
        output_cov.push(s.c * &cov * s.c.transpose() + dv * dv.transpose());
        let next = s.a * &cov * s.a.transpose() + bv * bv.transpose();
        state_cov.push(std::mem::replace(&mut cov, next));
    }
    state_cov.push(cov);
    Ok(Moments { state_mean: mean.states, state_cov, output_mean: mean.outputs, output_cov })
}
