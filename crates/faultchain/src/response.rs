//! The conditional moments of the residual (seed 000 eqs. (12)-(13)): the
//! fault-free mean and the variance, which additive faults do not change,
//! and the fault responses that superpose onto the mean (Sec. III-C):
//! g_i(k, τ), the residual at k caused by component i failing at τ.

use crate::error::FaultChainError;
use crate::model::{Detector, FaultComponent};
use fdcert_linsys::{Dynamics, StepMatrices, faer::Mat, propagate_moments};

/// r̂_k of the fault-free system and sqrt(Q_k), k = 0..=horizon.
pub(crate) struct Nominal {
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
}

/// The full input matrix [u; 0; 0] (faults and noise have zero mean).
fn mean_inputs<D: Dynamics>(det: &Detector<'_, D>) -> Mat<f64> {
    let (m, t) = (det.system.n_inputs(), det.known_input.ncols());
    Mat::from_fn(m, t, |i, j| if det.known.contains(&i) { det.known_input[(i - det.known.start, j)] } else { 0.0 })
}

/// Eqs. (12)-(13) without faults: the residual mean r̂_k and standard
/// deviation sqrt(Q_k), k = 0..=horizon.
///
/// # Errors
/// A non-positive variance at some step (the noise must reach the residual).
///
/// [ref: seed000 eqs. (12)-(13)]
pub fn residual_moments<D: Dynamics>(det: &Detector<'_, D>) -> Result<(Vec<f64>, Vec<f64>), FaultChainError> {
    let n = nominal(det, det.horizon())?;
    Ok((n.mean, n.sd))
}

/// Eqs. (12)-(13) without faults, k = 0..=last (the steps an analysis
/// reaches; propagating the rest of the horizon would be wasted work).
pub(crate) fn nominal<D: Dynamics>(det: &Detector<'_, D>, last: usize) -> Result<Nominal, FaultChainError> {
    let n = det.system.n_states();
    let inputs = mean_inputs(det);
    let m = propagate_moments(
        det.system,
        &det.x0,
        Mat::<f64>::zeros(n, n).as_ref(),
        inputs.subcols(0, (last + 1).min(inputs.ncols())),
        det.noise.clone(),
    )?;
    let mean: Vec<f64> = (0..m.output_mean.ncols()).map(|k| m.output_mean[(0, k)]).collect();
    let sd: Vec<f64> = m.output_cov.iter().map(|q| q[(0, 0)].max(0.0).sqrt()).collect();
    if let Some(k) = (0..sd.len()).find(|&k| !(sd[k].is_finite() && mean[k].is_finite())) {
        return Err(FaultChainError::InvalidParameter {
            name: "residual mean or variance",
            value: k as f64,
            expected: "finite at every step (the detector's state overflowed: an unstable filter or huge \
                       inputs; the value is the first bad step)",
        });
    }
    if let Some(k) = sd.iter().position(|&s| s <= 0.0) {
        return Err(FaultChainError::InvalidParameter {
            name: "residual variance Q_k",
            value: k as f64,
            expected: "positive at every step (noise must reach the residual; the value is the first bad step)",
        });
    }
    Ok(Nominal { mean, sd })
}

/// The fault-input columns of B_k and D_k as dense rows (n × f and 1 × f),
/// with A_k and C_k, for the hand-written small loops below.
struct Step {
    a: Vec<f64>,
    bf: Vec<f64>,
    c: Vec<f64>,
    df: Vec<f64>,
}

fn step_of(s: StepMatrices<'_>, fault: &std::ops::Range<usize>) -> Step {
    let n = s.a.nrows();
    let f = fault.len();
    Step {
        a: (0..n * n).map(|idx| s.a[(idx / n, idx % n)]).collect(),
        bf: (0..n * f).map(|idx| s.b[(idx / f, fault.start + idx % f)]).collect(),
        c: (0..n).map(|j| s.c[(0, j)]).collect(),
        df: (0..f).map(|j| s.d[(0, fault.start + j)]).collect(),
    }
}

/// The response to one fault alone (zero state, zero u, no noise) of a
/// component that fails at `start`: the change of the residual mean at
/// k = 0..=horizon, zero before `start` (seed 000 Sec. III-C, g_i(k, start)).
///
/// # Errors
/// A step beyond the system's horizon.
///
/// [ref: seed000 eqs. (12)-(13)]
pub fn fault_response<D: Dynamics>(
    det: &Detector<'_, D>,
    comp: &FaultComponent,
    start: usize,
    horizon: usize,
) -> Result<Vec<f64>, FaultChainError> {
    let n = det.system.n_states();
    let f = det.fault.len();
    let mut x = vec![0.0; n];
    let mut next = vec![0.0; n];
    let mut lam = vec![0.0; f];
    let mut out = vec![0.0; horizon + 1];
    for (k, o) in out.iter_mut().enumerate().skip(start) {
        let s = step_of(det.system.step(k)?, &det.fault);
        comp.signal.value_into(k - start, &mut lam);
        *o = dot(&s.c, &x) + dot(&s.df, &lam);
        for (i, v) in next.iter_mut().enumerate() {
            *v = dot(&s.a[i * n..(i + 1) * n], &x) + dot(&s.bf[i * f..(i + 1) * f], &lam);
        }
        std::mem::swap(&mut x, &mut next);
    }
    Ok(out)
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// How g_i(k, τ) is obtained.
pub(crate) enum Responses {
    /// LTI: g_i(k, τ) = h_i(k - τ), one simulation per component.
    Shift { h: Vec<Vec<f64>> },
    /// LTV: one running state per (component, failure time), advanced step by step.
    Superposition { states: Vec<Vec<f64>>, next_k: usize },
}

impl Responses {
    pub(crate) fn shift<D: Dynamics>(
        det: &Detector<'_, D>,
        comps: &[FaultComponent],
        horizon: usize,
    ) -> Result<Self, FaultChainError> {
        let h = comps.iter().map(|c| fault_response(det, c, 0, horizon)).collect::<Result<_, _>>()?;
        Ok(Responses::Shift { h })
    }

    pub(crate) fn superposition(comps: &[FaultComponent]) -> Self {
        Responses::Superposition { states: vec![Vec::new(); comps.len()], next_k: 0 }
    }

    /// Fills `resp[i][τ - 1] = g_i(k, τ)` for τ = 1..=k.  Superposition must be
    /// called for k = 0, 1, 2, … in order (every step advances the states).
    pub(crate) fn at<D: Dynamics>(
        &mut self,
        det: &Detector<'_, D>,
        comps: &[FaultComponent],
        k: usize,
        resp: &mut [Vec<f64>],
    ) -> Result<(), FaultChainError> {
        match self {
            Responses::Shift { h } => {
                for (r, hi) in resp.iter_mut().zip(h.iter()) {
                    r.clear();
                    r.extend((1..=k).map(|tau| hi[k - tau]));
                }
                Ok(())
            }
            Responses::Superposition { states, next_k } => {
                debug_assert_eq!(*next_k, k, "superposition advances one step at a time");
                let n = det.system.n_states();
                let f = det.fault.len();
                let s = step_of(det.system.step(k)?, &det.fault);
                let mut lam = vec![0.0; f];
                let mut x = vec![0.0; n];
                for ((comp, st), r) in comps.iter().zip(states.iter_mut()).zip(resp.iter_mut()) {
                    // A component failing at τ = k starts from a zero state now (τ >= 1).
                    if k >= 1 {
                        st.extend(std::iter::repeat_n(0.0, n));
                    }
                    r.clear();
                    let constant = comp.signal.is_constant();
                    if constant {
                        comp.signal.value_into(0, &mut lam);
                    }
                    let df_lam = dot(&s.df, &lam);
                    let bf_lam: Vec<f64> = (0..n).map(|i| dot(&s.bf[i * f..(i + 1) * f], &lam)).collect();
                    if constant && n == 1 {
                        // One state and a constant signal: two passes the compiler vectorises.
                        let (a, c, b) = (s.a[0], s.c[0], bf_lam[0]);
                        r.extend(st.iter().map(|&x| c * x + df_lam));
                        st.iter_mut().for_each(|x| *x = a * *x + b);
                        continue;
                    }
                    for (col, tau) in st.chunks_exact_mut(n).zip(1..=k) {
                        if constant {
                            r.push(dot(&s.c, col) + df_lam);
                            for (i, v) in x.iter_mut().enumerate() {
                                *v = dot(&s.a[i * n..(i + 1) * n], col) + bf_lam[i];
                            }
                        } else {
                            comp.signal.value_into(k - tau, &mut lam);
                            r.push(dot(&s.c, col) + dot(&s.df, &lam));
                            for (i, v) in x.iter_mut().enumerate() {
                                *v = dot(&s.a[i * n..(i + 1) * n], col) + dot(&s.bf[i * f..(i + 1) * f], &lam);
                            }
                        }
                        col.copy_from_slice(&x);
                    }
                }
                *next_k = k + 1;
                Ok(())
            }
        }
    }
}

/// Whether every step's matrices equal the first's up to `horizon`, so that
/// shifting is exact.
pub(crate) fn is_time_invariant<D: Dynamics>(sys: &D, horizon: usize) -> Result<bool, FaultChainError> {
    let first = sys.step(0)?;
    let same = |a: fdcert_linsys::faer::MatRef<'_, f64>, b: fdcert_linsys::faer::MatRef<'_, f64>| {
        (0..a.nrows()).all(|i| (0..a.ncols()).all(|j| a[(i, j)] == b[(i, j)]))
    };
    for k in 1..=horizon {
        let s = sys.step(k)?;
        if !(same(s.a, first.a) && same(s.b, first.b) && same(s.c, first.c) && same(s.d, first.d)) {
            return Ok(false);
        }
    }
    Ok(true)
}
