//! The FDI loop of SIMULATE (seed 003 Sec. 5.1.3 with Appendix B): the
//! two-level WSSR/SPRT logic runs over a trace's parity residuals and, when
//! a bank is given, a sensor's estimator switches to open loop at the
//! sample the logic isolates that sensor.  The plant of SIMULATE is driven
//! by its random controls only, so the decisions do not feed back into it
//! and the loop may run after the simulation.

use crate::accommodation::AccommodationBank;
use crate::error::{DetectError, require_len};
use crate::simulate::Trace;
use crate::two_level::{FdiEvent, TwoLevel};

/// What the FDI loop decided and estimated, one entry per sample (empty:
/// no loop ran).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FdiRun {
    /// The decisions, in order.
    pub events: Vec<FdiEvent>,
    /// The WSSR statistics after each sample.
    pub trigger_statistics: Vec<Vec<f64>>,
    /// The SPRT statistics after each sample.
    pub sprt_statistics: Vec<Vec<f64>>,
    /// ŷ(k) of the accommodation bank (empty without a bank).
    pub estimates: Vec<Vec<f64>>,
}

/// Runs `logic` over `trace.parity` and, with a bank, feeds it y(k), u(k)
/// after the logic's decision at k: an isolation of sensor i at sample k
/// (hypothesis i, 1-based) makes ŷ_i(k) the first open-loop estimate (B-6).
///
/// # Errors
/// Residual vectors the logic does not take, a bank over other signals
/// than the trace's, or an estimate the bank refuses.
///
/// [ref: seed003 Sec. 5.1.3; seed003 eqs. (B-4)-(B-6)]
pub fn run_fdi(
    trace: &Trace,
    logic: &mut TwoLevel,
    mut bank: Option<&mut AccommodationBank>,
) -> Result<FdiRun, DetectError> {
    let mut run = FdiRun::default();
    for (k, v) in trace.parity.iter().enumerate() {
        let events = logic.step(v)?;
        run.trigger_statistics.push(logic.trigger_statistics());
        run.sprt_statistics.push(logic.sprt_statistics());
        if let Some(bank) = bank.as_deref_mut() {
            for e in &events {
                if let FdiEvent::Isolated { sensor, .. } = e {
                    bank.declare_failed(sensor - 1)?;
                }
            }
            run.estimates.push(bank.step(&trace.outputs[k], &trace.controls[k])?);
        }
        run.events.extend(events);
    }
    Ok(run)
}

impl FdiRun {
    /// The first isolation as (sensor, 0-based; sample), if any (the
    /// two-level logic stops after it).
    ///
    /// [ref: support]
    pub fn isolation(&self) -> Option<(usize, usize)> {
        self.events.iter().find_map(|e| match *e {
            FdiEvent::Isolated { step, sensor } => Some((sensor - 1, step)),
            _ => None,
        })
    }

    /// ŷ(k) − δy_true(k): the accommodated estimates' errors against the
    /// outputs without noise and failures (empty without a bank).
    ///
    /// # Errors
    /// A trace of another length than the run's.
    ///
    /// [ref: beyond]
    pub fn estimate_errors(&self, trace: &Trace) -> Result<Vec<Vec<f64>>, DetectError> {
        if self.estimates.is_empty() {
            return Ok(Vec::new());
        }
        require_len("trace samples", self.estimates.len(), trace.true_outputs.len())?;
        Ok(self
            .estimates
            .iter()
            .zip(&trace.true_outputs)
            .map(|(e, t)| e.iter().zip(t).map(|(a, b)| a - b).collect())
            .collect())
    }
}
