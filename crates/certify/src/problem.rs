//! One certification problem: a residual generator with its fault, a
//! threshold test, the timing of the window, and the duplex architecture of
//! Hu & Seiler 2015 whose primary actuator the test monitors.  It yields
//! P_S,N (eq. (16)) from the FDI metrics of [`crate::metrics`], its kind, the
//! requirement verdict, and the threshold that minimises it.
//!
//! # Bounds stay bounds
//! Eq. (16) is `P_S,N = P[T1<=N]P[T2<=N] + P̂_F P[T1=N+1] P[T2<=N] +
//! Σ_k M(k) P[T1=k] P[T2=N+1]`: every coefficient of P̂_F and of each M(k)
//! is a probability, so P_S,N is non-decreasing in each metric.  Upper bounds
//! on the metrics therefore give an upper bound on P_S,N, and its kind is the
//! weakest of the metrics' kinds (tests/chain.rs checks the monotonicity over
//! random inputs).

use crate::error::{CertifyError, require};
use crate::metrics::{Ends, FdiMetrics, Kind, Metric, Missed, PointData, metrics_at, metrics_over};
use crate::miss_bound::halfspace_miss_bound;
use crate::persistence::{MAX_PERSISTENCE, persistence_metrics};
use crate::residual::{ResidualClass, ResidualModel};
use crate::robust_miss::RobustMiss;
use crate::verdict::Verdict;
use crate::worst_case::{EnvelopeBound, Options, Test, check_options, delta_grid, envelope_bound};
use fdcert_linsys::FaultSignal;
use fdcert_reliability::{
    FailureTime, FdiPerformance, Flight, IntervalTerms, MAX_INSPECTION_FLIGHTS, RegroupedTerms, closed_form,
    latent_interval, minimize_threshold, regrouped,
};
use rayon::prelude::*;
use serde::Serialize;

/// The most frames a window may have when the missed detection is tabulated
/// (8 bytes each); the closed form for independent frames has no such limit.
pub const MAX_TABLE_FRAMES: u64 = 100_000_000;

/// The sample rate, the window and the tolerated run of bad frames.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Timing {
    /// Frames per second.
    pub rate_hz: f64,
    /// The window, hours (1: the per-hour probability of the requirement).
    pub hours: f64,
    /// N0: consecutive bad frames that make a system failure.
    pub n0: u64,
}

impl Timing {
    /// N = hours × 3600 × rate, rounded, as `fdcert duplex` takes it, with
    /// N0 checked against it.
    ///
    /// # Errors
    /// A window below one frame or above 1e15 frames, a bad rate, N0 outside
    /// 1..=min(100000, N).
    ///
    /// [ref: support]
    pub fn frames(&self) -> Result<u64, CertifyError> {
        require(self.rate_hz > 0.0 && self.rate_hz.is_finite(), "timing.rate_hz", self.rate_hz, "positive and finite")?;
        require(self.hours > 0.0 && self.hours.is_finite(), "timing.hours", self.hours, "positive and finite")?;
        let n = self.hours * 3600.0 * self.rate_hz;
        require((0.5..=1e15).contains(&n), "timing.hours × 3600 × rate_hz", n, "a window of 1 to 1e15 frames")?;
        let frames = n.round() as u64;
        require(self.n0 >= 1, "timing.n0", self.n0 as f64, "at least 1 frame")?;
        require(self.n0 <= 100_000, "timing.n0", self.n0 as f64, "at most 100000 frames")?;
        require(self.n0 <= frames, "timing.n0", self.n0 as f64, "at most the window's N frames")?;
        Ok(frames)
    }
}

/// One actuator's failure law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Actuator {
    /// Mean time between failures, hours.
    pub mtbf_hours: f64,
    /// The shape β of a discrete Weibull law `P[T > k] = (1-q)^(k^β)` (β > 1:
    /// wear-out); `None` for the geometric law of an exponential lifetime.
    pub weibull_beta: Option<f64>,
}

impl Actuator {
    /// q = 1 - exp(-Δt/MTBF) per frame (Hu & Seiler 2015 Sec. 2.2).
    fn q(&self, rate_hz: f64) -> f64 {
        -(-1.0 / (rate_hz * self.mtbf_hours * 3600.0)).exp_m1()
    }

    fn failure_time(&self, name: &'static str, rate_hz: f64, n: u64) -> Result<FailureTime, CertifyError> {
        let m = self.mtbf_hours;
        require(m > 0.0 && m.is_finite(), name, m, "a positive, finite MTBF in hours")?;
        Ok(match self.weibull_beta {
            None => FailureTime::geometric(self.q(rate_hz), n)?,
            Some(beta) => FailureTime::discrete_weibull(self.q(rate_hz), beta, n)?,
        })
    }
}

/// The duplex architecture of Hu & Seiler 2015: a primary actuator monitored
/// by the FDI test and a backup switched in on an alarm, with an optional
/// common-cause shock that fails both at once.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Duplex {
    /// The primary's independent failure law.
    pub primary: Actuator,
    /// The backup's independent failure law.
    pub backup: Actuator,
    /// MTBF, hours, of a shock that fails both actuators in the same frame
    /// (T_i = min(A_i, C), Marshall-Olkin): the correlated failures of the
    /// appendix's eq. (A2) in a form with O(N) terms.
    pub common_cause_mtbf_hours: Option<f64>,
    /// The requirement on the failure probability per hour.
    pub requirement_per_hour: Option<f64>,
    /// M, flights (each the window of `timing.hours`) between inspections
    /// that find a latent backup failure.  With it, the per-hour probability
    /// is the average per flight hour over the interval
    /// ([`fdcert_reliability::latent_interval`]); geometric laws only.
    pub inspection_interval_flights: Option<u64>,
}

/// Everything one threshold yields.
#[derive(Debug, Clone, PartialEq)]
pub struct Certification {
    /// H of |r| > H, in the residual's units.
    pub threshold: f64,
    /// N, frames in the window.
    pub frames: u64,
    /// The class of the (nominal) residual.
    pub class: ResidualClass,
    /// The two FDI metrics.
    pub metrics: FdiMetrics,
    /// The three terms of eq. (16).
    pub terms: RegroupedTerms,
    /// The three terms at the lower metrics that give P_S,N's lower end
    /// (`None` when the metrics are exact: the terms' own bands bracket them).
    pub terms_lower: Option<RegroupedTerms>,
    /// P_S,N over the window.
    pub p_system: Metric,
    /// The per-hour probability the requirement is stated in: P_S,N / hours,
    /// or with an inspection interval the average over its flights,
    /// E_M / (M × hours).
    pub p_per_hour: Metric,
    /// The inspection interval's terms, when one is given.
    pub interval: Option<IntervalTerms>,
    /// P[A_i <= N] of the primary's and the backup's independent failure modes.
    pub q_hat: (f64, f64),
    /// P[C <= N] of the common-cause shock (0 without one).
    pub common_cause_hat: f64,
    /// The verdict, when a requirement is given.
    pub verdict: Option<Verdict>,
}

impl Certification {
    /// What the threshold search minimises: the failure probability per
    /// window, P_S,N, or with an inspection interval its average over the
    /// interval's flights, E_M / M (the quantity the requirement checks).
    ///
    /// [ref: beyond]
    pub fn objective(&self) -> f64 {
        self.interval.map_or(self.p_system.value, |t| t.average_per_flight)
    }
}

/// The threshold that minimises [`Certification::objective`] (or its bound).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The certification at H*.
    pub at: Certification,
    /// Where the objective is <= 1.01 of its minimum: where it is wide, the argmin alone means little.
    pub flat_interval: (f64, f64),
    /// The searched interval of H.
    pub searched: (f64, f64),
    /// The objective (per window) on the search grid: (H, value).
    pub curve: Vec<(f64, f64)>,
}

/// A certification problem (see the module doc).
#[derive(Debug, Clone)]
pub struct Problem {
    model: ResidualModel,
    fault: FaultSignal,
    timing: Timing,
    duplex: Duplex,
    options: Options,
    frames: u64,
    nominal: PointData,
    grid: Vec<PointData>,
    robust: Option<RobustMiss>,
    persistence: Option<usize>,
}

/// A lower P_S,N is lowered by this factor for the rounding of eq. (16)'s sums
/// (each term a product of probabilities accurate to 1e-13, summed over N frames compensated).
const LOWER_ROUNDING: f64 = 1.0 - 1e-12;
/// The flat interval is where P_S,N is within this factor of its minimum.
const FLAT_FACTOR: f64 = 1.01;
/// Grid step of the threshold search, in nominal residual standard deviations.
const SEARCH_STEP: f64 = 0.25;
/// Golden sections and the flat interval's ends, in nominal standard deviations.
const SEARCH_TOL: f64 = 1e-6;
/// The search's upper end, in nominal standard deviations above the largest fault mean.
const SEARCH_MARGIN: f64 = 12.0;
/// No threshold beyond this many nominal standard deviations is searched
/// (the first-order method's domain ends at 38).
const SEARCH_LIMIT: f64 = 30.0;

impl Problem {
    /// Validates the inputs and prepares the residual statistics (the
    /// autocovariances and the fault response, at every Δ of the grid).
    ///
    /// # Errors
    /// A residual sampled at another rate than `timing.rate_hz`, bad timing,
    /// failure laws, fault, requirement or options; an unstable residual
    /// anywhere on the Δ grid; a tabulated window above [`MAX_TABLE_FRAMES`].
    ///
    /// [ref: beyond]
    pub fn new(
        model: ResidualModel,
        fault: FaultSignal,
        timing: Timing,
        duplex: Duplex,
        options: Options,
    ) -> Result<Self, CertifyError> {
        crate::residual::check_fault(&fault)?;
        let frames = timing.frames()?;
        let nominal_sys = model.at(&model.nominal_delta())?;
        let dt = nominal_sys.system().dt();
        require(
            (dt * timing.rate_hz - 1.0).abs() <= 1e-9,
            "residual.dt",
            dt,
            "the frame period 1 / timing.rate_hz (the residual runs once per frame)",
        )?;
        duplex.primary.failure_time("architecture.primary_mtbf_hours", timing.rate_hz, 1)?;
        duplex.backup.failure_time("architecture.backup_mtbf_hours", timing.rate_hz, 1)?;
        if let Some(m) = duplex.common_cause_mtbf_hours {
            require(
                m > 0.0 && m.is_finite(),
                "architecture.common_cause_mtbf_hours",
                m,
                "a positive, finite MTBF in hours",
            )?;
        }
        if let Some(r) = duplex.requirement_per_hour {
            require(r > 0.0 && r <= 1.0, "architecture.requirement_per_hour", r, "a probability in (0, 1]")?;
        }
        if let Some(m) = duplex.inspection_interval_flights {
            let name = "architecture.inspection_interval_flights";
            require((1..=MAX_INSPECTION_FLIGHTS).contains(&m), name, m as f64, "1 to 1e7 flights")?;
            let beta = duplex.primary.weibull_beta.or(duplex.backup.weibull_beta);
            require(
                beta.is_none(),
                name,
                m as f64,
                "used with geometric failure laws only (a discrete Weibull unit's law depends on the flights behind it)",
            )?;
        }
        if !model.ranges().is_empty() {
            check_options(&options)?;
        }
        let mut problem = Problem {
            model,
            fault,
            timing,
            duplex,
            options,
            frames,
            nominal: PointData {
                delta: vec![],
                class: ResidualClass::General,
                beta: vec![],
                tail: None,
                means: vec![],
            },
            grid: Vec::new(),
            robust: None,
            persistence: None,
        };
        problem.nominal = problem.point(&problem.model.nominal_delta())?;
        let tabulated = !(problem.nominal.class == ResidualClass::Independent
            && problem.fault.is_constant()
            && problem.model.ranges().is_empty());
        if tabulated && frames > MAX_TABLE_FRAMES {
            return Err(CertifyError::InvalidParameter {
                name: "timing.hours × 3600 × rate_hz",
                value: frames as f64,
                expected: "at most 1e8 frames when the missed detection is tabulated per failure frame",
            });
        }
        if !problem.model.ranges().is_empty() {
            let deltas = delta_grid(problem.model.ranges(), problem.options.grid_points);
            problem.grid = deltas.par_iter().map(|d| problem.point(d)).collect::<Result<Vec<_>, _>>()?;
            if problem.model.ranges().len() == 1 {
                let axis: Vec<f64> = problem.grid.iter().map(|p| p.delta[0]).collect();
                problem.robust = match RobustMiss::new(&problem.model, &problem.fault, timing.n0 as usize, &axis) {
                    Ok(r) => Some(r),
                    // The interval recursion overflowed: the missed detection stays a grid estimate.
                    Err(CertifyError::InvalidParameter { name: "fault response interval", .. }) => None,
                    Err(e) => return Err(e),
                };
            }
        }
        Ok(problem)
    }

    fn point(&self, delta: &[f64]) -> Result<PointData, CertifyError> {
        let r = self.model.at(delta)?;
        let n0 = self.timing.n0 as usize;
        let (beta, tail) = r.autocovariances_with_tail(n0.max(3), self.frames)?;
        if beta[0].is_nan() || beta[0] <= 0.0 {
            return Err(CertifyError::InvalidParameter {
                name: "residual noise variance",
                value: beta[0],
                expected: "positive (the noise inputs must reach the residual)",
            });
        }
        Ok(PointData { delta: delta.to_vec(), class: r.class(), beta, tail, means: r.fault_means(&self.fault, n0)? })
    }

    /// The decision becomes the m-consecutive persistence rule: the alarm
    /// once |r| > H in `m` frames in a row (exact for independent frames,
    /// upper bounds otherwise; the crate's `persistence` module has the
    /// derivation).  m = 1 is the threshold test.
    ///
    /// # Errors
    /// m of 0 or above 1000; a residual with uncertain parameters (not
    /// implemented: the rule is certified for one residual); a window above
    /// [`MAX_TABLE_FRAMES`] (the missed detection is tabulated per failure frame).
    ///
    /// [ref: beyond]
    pub fn with_persistence(mut self, m: usize) -> Result<Self, CertifyError> {
        let name = "decision.persistence";
        require((1..=MAX_PERSISTENCE).contains(&m), name, m as f64, "between 1 and 1000 frames")?;
        require(
            self.model.ranges().is_empty(),
            name,
            m as f64,
            "used without [uncertainty] (the rule is certified for one residual)",
        )?;
        require(
            m == 1 || self.frames <= MAX_TABLE_FRAMES,
            "timing.hours × 3600 × rate_hz",
            self.frames as f64,
            "at most 1e8 frames with a persistence rule (its missed detection is tabulated per failure frame)",
        )?;
        self.persistence = Some(m);
        Ok(self)
    }

    /// m of the persistence rule, when one is set ([`Problem::with_persistence`]).
    ///
    /// [ref: support]
    pub fn persistence(&self) -> Option<usize> {
        self.persistence
    }

    /// N, frames in the window.
    ///
    /// [ref: support]
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// The timing.
    ///
    /// [ref: support]
    pub fn timing(&self) -> &Timing {
        &self.timing
    }

    /// The residual model.
    ///
    /// [ref: support]
    pub fn model(&self) -> &ResidualModel {
        &self.model
    }

    /// The fault.
    ///
    /// [ref: support]
    pub fn fault(&self) -> &FaultSignal {
        &self.fault
    }

    /// The nominal residual's standard deviation √β0.
    ///
    /// [ref: support]
    pub fn nominal_sd(&self) -> f64 {
        self.nominal.beta[0].sqrt()
    }

    /// The nominal residual's autocovariances β_0 … (at least N0 and 3 lags) and fault means.
    ///
    /// [ref: support]
    pub fn nominal_statistics(&self) -> (&[f64], &[f64]) {
        (&self.nominal.beta, &self.nominal.means)
    }

    /// The primary's and backup's failure laws over the window.
    ///
    /// # Errors
    /// Invalid laws (checked by [`Problem::new`]).
    ///
    /// [ref: support]
    pub fn failure_times(&self) -> Result<(FailureTime, FailureTime), CertifyError> {
        let (rate, n) = (self.timing.rate_hz, self.frames);
        Ok((
            self.duplex.primary.failure_time("architecture.primary_mtbf_hours", rate, n)?,
            self.duplex.backup.failure_time("architecture.backup_mtbf_hours", rate, n)?,
        ))
    }

    /// The envelope bound at a threshold (for an uncertain residual).
    fn envelope(&self, threshold: f64) -> Result<Option<EnvelopeBound>, CertifyError> {
        match self.model.uncertain_noise() {
            Some(sys) => {
                let test = Test { threshold, frames: self.frames };
                Ok(Some(envelope_bound(&sys, test, &self.options)?))
            }
            _ => Ok(None),
        }
    }

    /// The analysis at threshold H (residual units).
    ///
    /// # Errors
    /// A threshold that is not positive and finite; a kernel's domain (e.g.
    /// H above 38 residual standard deviations for a first-order residual).
    ///
    /// [ref: beyond]
    pub fn certify(&self, threshold: f64) -> Result<Certification, CertifyError> {
        require(threshold > 0.0 && threshold.is_finite(), "decision.threshold", threshold, "positive and finite")?;
        let envelope = self.envelope(threshold)?;
        self.certify_with(threshold, envelope.as_ref(), Ends::Both)
    }

    fn certify_with(
        &self,
        threshold: f64,
        envelope: Option<&EnvelopeBound>,
        ends: Ends,
    ) -> Result<Certification, CertifyError> {
        let n = self.frames;
        let metrics = if self.grid.is_empty() {
            match self.persistence {
                Some(m) if m > 1 => persistence_metrics(&self.nominal, threshold, n, m)?,
                _ => metrics_at(&self.nominal, threshold, n, ends)?,
            }
        } else {
            let bounds = self
                .grid
                .par_iter()
                .map(|p| halfspace_miss_bound(&p.beta, &p.means, threshold))
                .collect::<Result<Vec<_>, _>>()?;
            let robust = self.robust.as_ref().map(|r| r.bound(&self.grid, &bounds, threshold));
            metrics_over(&self.grid, &bounds, envelope, robust.as_ref(), threshold, n, ends)?
        };
        let (primary, backup) = self.failure_times()?;
        let (q1_hat, q2_hat) = (primary.fails_within(), backup.fails_within());
        let terms = match (&metrics.missed, primary.per_frame_q(), backup.per_frame_q()) {
            // Independent frames, a bias, geometric failures: the closed form of
            // eqs. (22)-(24), as `fdcert duplex` evaluates it.
            (Missed::Iid(single), Some(q1), Some(q2))
                if self.duplex.primary.weibull_beta.is_none() && self.duplex.backup.weibull_beta.is_none() =>
            {
                let t = closed_form(q1, q2, single.p_f, single.p_d, self.timing.n0, n)?;
                RegroupedTerms {
                    both_fail: q1_hat * q2_hat,
                    false_alarm_backup_fails: t.false_alarm,
                    missed_backup_healthy: t.missed_detection * backup.survives(),
                }
            }
            _ => regrouped(&primary, &backup, &metrics.performance(self.timing.n0, n)?)?,
        };
        // Eq. (A2) with T_i = min(A_i, C): P_S,N = P[C <= N] + P[C > N] × (eq. (16) for A_1, A_2).
        let common_cause_hat = self.common_cause_hat();
        let survive = 1.0 - common_cause_hat;
        let with_common_cause = |terms: RegroupedTerms| RegroupedTerms {
            both_fail: common_cause_hat + survive * terms.both_fail,
            false_alarm_backup_fails: survive * terms.false_alarm_backup_fails,
            missed_backup_healthy: survive * terms.missed_backup_healthy,
        };
        let terms = with_common_cause(terms);
        // Eq. (16) at the lower metrics of one residual bounds P_S,N below (it is non-decreasing in each).
        let lower_performances = metrics
            .lower_points
            .iter()
            .map(|l| FdiPerformance::tabulated(l.false_alarm, l.missed.clone()))
            .collect::<Result<Vec<_>, _>>()?;
        let mut terms_lower: Option<RegroupedTerms> = None;
        for performance in &lower_performances {
            let t = with_common_cause(regrouped(&primary, &backup, performance)?);
            if terms_lower.is_none_or(|best| t.p_system() > best.p_system()) {
                terms_lower = Some(t);
            }
        }
        let p_lower = terms_lower.map_or(0.0, |t| t.p_system());
        let kind = metrics.false_alarm.kind.weakest(metrics.missed_detection.kind);
        // An estimate has no error band; otherwise the worse of the two, and the sum's rounding.
        let rel_error = if kind == Kind::Estimate {
            f64::NAN
        } else {
            metrics.false_alarm.rel_error.max(metrics.missed_detection.rel_error) + 1e-13
        };
        let method = "Hu & Seiler 2015 eq. (16) with the FDI metrics above (non-decreasing in each)";
        let value = terms.p_system();
        let exact = lower_performances.is_empty() && kind == Kind::Exact;
        let lower = if exact { value * (1.0 - rel_error) } else { p_lower * LOWER_ROUNDING };
        let p_system = Metric { value, kind, method: method.into(), rel_error, lower: lower.min(value) };
        let interval = match self.duplex.inspection_interval_flights {
            Some(flights) => {
                let performance = metrics.performance(self.timing.n0, n)?;
                let flight =
                    Flight::from_window(&primary, &backup, &performance)?.with_common_cause(common_cause_hat)?;
                // The interval's chain is non-decreasing in both metrics too: at the lower metrics it bounds below.
                let mut average_lower = 0.0f64;
                for performance in &lower_performances {
                    let low =
                        Flight::from_window(&primary, &backup, performance)?.with_common_cause(common_cause_hat)?;
                    average_lower = average_lower.max(latent_interval(&low, flights)?.average_per_flight);
                }
                Some((latent_interval(&flight, flights)?, flight, average_lower))
            }
            None => None,
        };
        let p_per_hour = match &interval {
            None => Metric {
                value: p_system.value / self.timing.hours,
                lower: p_system.lower / self.timing.hours,
                ..p_system.clone()
            },
            Some((terms, flight, average_lower)) => {
                let e = terms.expected_failures;
                // The chain is non-decreasing in both metrics: at the metrics raised by their error it
                // bounds the chain at any metrics within that error; add its own rounding.
                let rel_error = if kind == Kind::Estimate {
                    f64::NAN
                } else {
                    let raised = latent_interval(&flight.with_metrics_raised(rel_error), terms.flights)?;
                    let chain_rounding = (2 * terms.flights + 8) as f64 * f64::EPSILON / 2.0;
                    // E_M = 0 only where no failure can happen, and then the raised chain is 0 too.
                    let raise = if e > 0.0 { (raised.expected_failures - e) / e } else { 0.0 };
                    raise + chain_rounding + 1e-13
                };
                let value = terms.average_per_flight / self.timing.hours;
                let lower =
                    if exact { value * (1.0 - rel_error) } else { average_lower / self.timing.hours * LOWER_ROUNDING };
                Metric {
                    value,
                    lower: lower.min(value),
                    kind,
                    method: format!(
                        "average over an inspection interval of {} flights (latent backup failures carried from \
                         flight to flight), per flight hour",
                        terms.flights
                    ),
                    rel_error,
                }
            }
        };
        let verdict = self.duplex.requirement_per_hour.map(|r| Verdict::of(&p_per_hour, r));
        Ok(Certification {
            threshold,
            frames: n,
            class: self.nominal.class,
            metrics,
            terms,
            terms_lower,
            p_system,
            p_per_hour,
            interval: interval.map(|(terms, _, _)| terms),
            q_hat: (q1_hat, q2_hat),
            common_cause_hat,
            verdict,
        })
    }

    /// The requirement per hour, if any.
    ///
    /// [ref: support]
    pub fn requirement_per_hour(&self) -> Option<f64> {
        self.duplex.requirement_per_hour
    }

    /// The architecture.
    ///
    /// [ref: support]
    pub fn duplex(&self) -> &Duplex {
        &self.duplex
    }

    /// P[C <= N] = 1 - (1 - q_c)^N of the common-cause shock, computed on its small side.
    fn common_cause_hat(&self) -> f64 {
        self.duplex.common_cause_mtbf_hours.map_or(0.0, |m| {
            let q = Actuator { mtbf_hours: m, weibull_beta: None }.q(self.timing.rate_hz);
            0.0 - (self.frames as f64 * (-q).ln_1p()).exp_m1()
        })
    }

    /// The threshold H* that minimises [`Certification::objective`] (P_S,N,
    /// or its average over an inspection interval; a bound or an estimate, as
    /// the metrics are): a grid of 0.25 nominal standard deviations σ on
    /// [0.5σ, min(max|μ| + 12σ, 30σ)], then [`minimize_threshold`] (golden
    /// sections on its log and the flat interval where it is <= 1.01 of the minimum, to 1e-6 σ).  For an uncertain residual the envelope's
    /// frequency grid is fixed at the search's first threshold and the bound
    /// recomputed with its own convergence test at H*.  The search compares
    /// upper ends only; the lower bounds (most of a general residual's cost)
    /// are computed at H* alone.
    ///
    /// # Errors
    /// Those of [`Problem::certify`].
    ///
    /// [ref: beyond]
    pub fn optimize(&self) -> Result<Design, CertifyError> {
        let sd = self.nominal_sd();
        let top_mean = self.nominal.means.iter().fold(0.0f64, |a, m| a.max(m.abs())) / sd;
        let (lo, hi) = (0.5 * sd, (top_mean + SEARCH_MARGIN).min(SEARCH_LIMIT) * sd);
        let steps = ((hi - lo) / (SEARCH_STEP * sd)).ceil().max(2.0) as usize;
        let grid: Vec<f64> = (0..=steps).map(|i| lo + (hi - lo) * i as f64 / steps as f64).collect();
        let envelope = self.envelope(grid[steps / 2])?;
        let env = envelope.as_ref();
        // The search ranks thresholds by the objective, an upper end: the lower ends are computed at H* only.
        let value = |h: f64| self.certify_with(h, env, Ends::UpperOnly).map(|c| c.objective());
        let values = grid.par_iter().map(|&h| value(h)).collect::<Result<Vec<_>, _>>()?;
        let found = minimize_threshold(&grid, &values, value, SEARCH_TOL * sd, FLAT_FACTOR)?;
        Ok(Design {
            at: self.certify(found.h_star)?,
            flat_interval: found.flat_interval,
            searched: (lo, hi),
            curve: grid.into_iter().zip(values).collect(),
        })
    }
}
