//! The two FDI metrics Hu & Seiler 2015 (Sec. 2.2) need, from the residual's
//! own dynamics, each labelled with what it is: the N-step false alarm
//! P[T_S <= N | T_1 = N+1] and the missed detection P[T_S >= k+N0 | T_1 = k]
//! for every failure frame k, for the threshold test |r| > H.
//!
//! | residual | false alarm | missed detection |
//! |---|---|---|
//! | independent frames | exact, eq. (4) | exact, eq. (5) with a time-varying P_D |
//! | first order (AR(1)) | exact, [`fdcert_gauss::ar1_false_alarm`] | exact, [`fdcert_gauss::ar1_detection`] |
//! | general | upper bound: min of the extended Sidak (eq. (20)) and third-order bounds | upper bound: [`halfspace_miss_bound`] |
//! | uncertain, one parameter | upper bound over Δ: the spectral envelope α_N^(2) | upper bound over Δ: [`crate::robust_miss`] |
//! | uncertain, several | upper bound over Δ: the spectral envelope α_N^(2) (branch-and-bound envelope) | estimate: worst per-Δ bound on the Δ grid |
//!
//! Every metric also carries a rigorous lower end, so that it is a bracket:
//! an exact value's own band; for a general residual
//! [`fdcert_gauss::union_lower_bound`] (the false alarm) and
//! [`tilted_miss_lower_bound`] (the missed detection); over Δ, the lower
//! bounds at one Δ of the grid (the worst case is at least the value there).

use crate::error::CertifyError;
use crate::miss_bound::{FaultBox, MissBound};
use crate::residual::ResidualClass;
use crate::robust_miss::RobustMissBound;
use crate::worst_case::{EnvelopeBound, Test};
use fdcert_gauss::{
    Bracket, ar1_detection, box_escape, extended_sidak_bound, prob_outside, sidak_bound, third_order_sidak_bound,
    union_lower_bound,
};
use fdcert_reliability::{FdiPerformance, SingleFrame};
use serde::Serialize;

/// What a number is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Kind {
    /// The value itself, to the stated relative accuracy.
    #[serde(rename = "exact")]
    Exact,
    /// A rigorous upper bound on the value (evaluated to the stated accuracy).
    #[serde(rename = "upper bound")]
    UpperBound,
    /// Neither: a statistical estimate or the worst case over a finite grid.
    #[serde(rename = "estimate")]
    Estimate,
}

impl Kind {
    /// The weaker of two kinds (exact < upper bound < estimate): what a
    /// quantity monotone in both is.
    ///
    /// [ref: support]
    pub fn weakest(self, other: Kind) -> Kind {
        self.max(other)
    }

    /// "exact", "upper bound" or "estimate".
    ///
    /// [ref: support]
    pub fn name(self) -> &'static str {
        match self {
            Kind::Exact => "exact",
            Kind::UpperBound => "upper bound",
            Kind::Estimate => "estimate",
        }
    }
}

/// A number with its kind, the method that gave it, and its relative accuracy.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metric {
    /// The value.
    pub value: f64,
    /// Exact, upper bound or estimate.
    pub kind: Kind,
    /// How it was computed, in words.
    pub method: String,
    /// The documented relative accuracy of the computation (for a bound: of
    /// evaluating the bound); an estimate over a grid has none (NaN).
    pub rel_error: f64,
    /// A rigorous lower bound on the quantity, its evaluation error included
    /// (an exact value lowered by its error; 0 where nothing better is known).
    pub lower: f64,
}

impl Metric {
    /// The bracket that holds the quantity: [`Metric::lower`] and the value
    /// raised by its error (an exact value or an upper bound), or 1 for an
    /// estimate, which bounds nothing from above.
    ///
    /// [ref: beyond]
    pub fn bracket(&self) -> Bracket {
        let e = if self.rel_error.is_nan() { 0.0 } else { self.rel_error };
        let upper = match self.kind {
            Kind::Estimate => 1.0,
            Kind::Exact | Kind::UpperBound => self.value * (1.0 + e),
        };
        Bracket::new(self.lower, upper)
    }

    /// The metric with its lower end raised to `lower` (never above the value).
    pub(crate) fn at_least(mut self, lower: f64) -> Metric {
        self.lower = self.lower.max(lower.min(self.value));
        self
    }
}

/// Lower bounds on both metrics at one residual (one Δ): the form a lower
/// bound on P_S,N takes (eq. (16) at the lower metrics of one residual).
#[derive(Debug, Clone, PartialEq)]
pub struct LowerPoint {
    /// A lower bound on the N-step false alarm.
    pub false_alarm: f64,
    /// Lower bounds on M(k), k = 1..=N.
    pub missed: Vec<f64>,
}

/// The missed-detection table M(k), k = 1..=N.
#[derive(Debug, Clone, PartialEq)]
pub enum Missed {
    /// Independent frames with a constant P_D (a bias): seed 002 eq. (5) itself.
    Iid(SingleFrame),
    /// One value per failure frame.
    Table(Vec<f64>),
    /// One value for every failure frame (a bound that holds for all k).
    Constant(f64),
}

/// Both metrics at one threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct FdiMetrics {
    /// P[T_S <= N | T_1 = N + 1].
    pub false_alarm: Metric,
    /// max_k P[T_S >= k+N0 | T_1 = k] (= the value at k = 1: M is non-increasing in k).
    pub missed_detection: Metric,
    /// The whole table.
    pub missed: Missed,
    /// The Δ where the missed detection's worst case was found (uncertain
    /// residuals): a grid point, or the ends of the Δ cell of a bound over the range.
    pub worst_missed_delta: Option<Vec<f64>>,
    /// The worst per-Δ missed-detection bound on the grid, beside a bound over the range.
    pub gridded_missed: Option<f64>,
    /// The Δ of the gridded false-alarm worst case (uncertain residuals).
    pub worst_false_alarm_delta: Option<Vec<f64>>,
    /// The gridded false-alarm worst case, beside a rigorous envelope bound.
    pub gridded_false_alarm: Option<f64>,
    /// Lower bounds on both metrics at the residuals (Δs) they were found at;
    /// empty when both metrics are exact (their own bands bracket P_S,N).
    pub lower_points: Vec<LowerPoint>,
}

impl FdiMetrics {
    /// The metrics of one residual (no uncertainty, so no Δ fields).
    pub(crate) fn of_one_residual(false_alarm: Metric, missed_detection: Metric, missed: Missed) -> Self {
        FdiMetrics {
            false_alarm,
            missed_detection,
            missed,
            worst_missed_delta: None,
            gridded_missed: None,
            worst_false_alarm_delta: None,
            gridded_false_alarm: None,
            lower_points: Vec::new(),
        }
    }

    /// The metrics with the lower bounds of one residual.
    pub(crate) fn with_lower_point(mut self, point: LowerPoint) -> Self {
        self.lower_points = vec![point];
        self
    }

    /// The metrics in the form the duplex analysis takes.
    ///
    /// # Errors
    /// Tables that are not probabilities (never, for computed metrics).
    ///
    /// [ref: support]
    pub fn performance(&self, n0: u64, n: u64) -> Result<FdiPerformance, CertifyError> {
        Ok(match &self.missed {
            Missed::Iid(single) => FdiPerformance::iid(*single, n0, n)?,
            Missed::Table(t) => FdiPerformance::tabulated(self.false_alarm.value, t.clone())?,
            Missed::Constant(c) => FdiPerformance::tabulated(self.false_alarm.value, vec![*c; n as usize])?,
        })
    }
}

/// The statistics of the residual at one Δ that the metrics need; none depends on the threshold.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PointData {
    pub delta: Vec<f64>,
    pub class: ResidualClass,
    /// β_0 … β_L, L >= max(N0, 3) (as far as [`crate::Residual::autocovariances_with_tail`] went).
    pub beta: Vec<f64>,
    /// A bound on |β_d|/β_0 for every d > L, when one is known.
    pub tail: Option<f64>,
    /// The fault's residual means in frames k … k+N0-1.
    pub means: Vec<f64>,
}

/// The documented accuracies used in [`Metric::rel_error`].
const IID_ACCURACY: f64 = 1e-13;
const AR1_ACCURACY: f64 = 1e-10;
const BOUND_ACCURACY: f64 = 1e-10;

/// A metric; an exact one's lower end is its value lowered by its error, a bound's is 0 until raised.
pub(crate) fn metric(value: f64, kind: Kind, method: &str, rel_error: f64) -> Metric {
    let lower = if kind == Kind::Exact { value * (1.0 - rel_error) } else { 0.0 };
    Metric { value, kind, method: method.to_string(), rel_error, lower }
}

/// Lower bounds on both metrics of one general residual.
pub(crate) fn lower_point(p: &PointData, threshold: f64, n: u64) -> Result<LowerPoint, CertifyError> {
    let fault = FaultBox::new(&p.beta, &p.means, threshold)?;
    let false_alarm = union_lower_bound(&p.beta, p.tail, threshold, n)?;
    Ok(lower_point_of(p, &fault, &fault.halfspace(), false_alarm, n))
}

/// [`lower_point`] from the residual's box, its half-space bound and the false alarm's lower bound.
fn lower_point_of(p: &PointData, fault: &FaultBox, upper: &MissBound, false_alarm: f64, n: u64) -> LowerPoint {
    LowerPoint { false_alarm, missed: fault.tilted_lower(upper).table(&p.beta, p.tail, fault.threshold(), n) }
}

/// The false alarm of one residual (no uncertainty).
pub(crate) fn false_alarm_at(p: &PointData, threshold: f64, n: u64) -> Result<Metric, CertifyError> {
    let sd = p.beta[0].sqrt();
    let p1 = prob_outside(threshold, 0.0, sd);
    Ok(match p.class {
        ResidualClass::Independent => metric(
            sidak_bound(p1, n)?,
            Kind::Exact,
            "independent frames: 1 - (1 - P_F)^N (Hu & Seiler 2015 eq. (4))",
            IID_ACCURACY,
        ),
        ResidualClass::FirstOrder => unreachable!("first-order residuals take both metrics from ar1_detection"),
        ResidualClass::General if n == 1 => metric(p1, Kind::Exact, "one frame: P(|r| > H)", IID_ACCURACY),
        ResidualClass::General if n == 2 => metric(
            p1 + box_escape(threshold / sd, p.beta[1] / p.beta[0]),
            Kind::Exact,
            "two frames: P(|r_1| > H) + P(|r_1| <= H < |r_2|)",
            BOUND_ACCURACY,
        ),
        ResidualClass::General => {
            general_false_alarm(p, threshold, n, union_lower_bound(&p.beta, p.tail, threshold, n)?)?
        }
    })
}

/// The general residual's N-step false alarm for N >= 3: the smaller Sidak-type upper bound, its lower end `lower`.
fn general_false_alarm(p: &PointData, threshold: f64, n: u64, lower: f64) -> Result<Metric, CertifyError> {
    let ext = extended_sidak_bound(p.beta[0], p.beta[1], threshold, n)?;
    let third = third_order_sidak_bound(p.beta[0], p.beta[1], p.beta[2], threshold, n)?;
    let upper = if third <= ext {
        metric(third, Kind::UpperBound, "third-order Sidak-type bound 1 - (Q3/Q2)^(N-3) Q3", BOUND_ACCURACY)
    } else {
        metric(
            ext,
            Kind::UpperBound,
            "extended Sidak bound 1 - (Q2/Q1)^(N-2) Q2 (Hu & Seiler eq. (20))",
            BOUND_ACCURACY,
        )
    };
    Ok(upper.at_least(lower))
}

/// Which ends of the metrics a computation needs: the threshold search ranks
/// thresholds by the upper ends alone, so it skips the lower bounds (most of
/// a general residual's cost) and only the chosen threshold gets both.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Ends {
    /// The bracket [lower, upper] of every metric.
    Both,
    /// The values (upper ends) only; every lower end is 0.
    UpperOnly,
}

/// Both metrics of one residual (no uncertainty).
pub(crate) fn metrics_at(p: &PointData, threshold: f64, n: u64, ends: Ends) -> Result<FdiMetrics, CertifyError> {
    let sd = p.beta[0].sqrt();
    let with = FdiMetrics::of_one_residual;
    match p.class {
        ResidualClass::Independent => {
            let false_alarm = false_alarm_at(p, threshold, n)?;
            let p_f = prob_outside(threshold, 0.0, sd);
            let method = "independent frames: (1 - P_F)^(k-1) Π_i (1 - P_D,i) (Hu & Seiler 2015 eq. (5))";
            if p.means.iter().all(|&m| m == p.means[0]) {
                let single = SingleFrame { p_f, p_d: prob_outside(threshold, p.means[0], sd) };
                let m1 = FdiPerformance::iid(single, p.means.len() as u64, n)?.missed(1);
                return Ok(with(false_alarm, metric(m1, Kind::Exact, method, IID_ACCURACY), Missed::Iid(single)));
            }
            let ln_fault: f64 = p.means.iter().map(|&m| (-prob_outside(threshold, m, sd)).ln_1p()).sum();
            let ln_keep = (-p_f).ln_1p();
            let table: Vec<f64> = (0..n).map(|k| (k as f64 * ln_keep + ln_fault).exp()).collect();
            Ok(with(false_alarm, metric(table[0], Kind::Exact, method, IID_ACCURACY), Missed::Table(table)))
        }
        ResidualClass::FirstOrder => {
            let d = ar1_detection(p.beta[0], p.beta[1], threshold, &p.means, n)?;
            let false_alarm = metric(
                d.false_alarm,
                Kind::Exact,
                "first-order residual: Nyström recursion of the alarm-free density",
                AR1_ACCURACY,
            );
            let missed_detection = metric(
                d.missed[0],
                Kind::Exact,
                "first-order residual: alarm-free density times the backward fault functional",
                AR1_ACCURACY,
            );
            Ok(with(false_alarm, missed_detection, Missed::Table(d.missed)))
        }
        ResidualClass::General => {
            let fault = FaultBox::new(&p.beta, &p.means, threshold)?;
            let fa_lower = match ends {
                Ends::Both => union_lower_bound(&p.beta, p.tail, threshold, n)?,
                Ends::UpperOnly => 0.0,
            };
            let false_alarm =
                if n <= 2 { false_alarm_at(p, threshold, n)? } else { general_false_alarm(p, threshold, n, fa_lower)? };
            let b = fault.halfspace();
            let minimax = fault.minimax().unwrap_or(1.0);
            let (value, method) = if minimax < b.value {
                (minimax, "Botev's minimax exponential tilting: its saddle-point value bounds the N0 frames' box")
            } else if b.halfspace < b.single_frame {
                (b.value, "half-space bound Φ̄(c(v)/√(vᵀΣv)) at the dominating point of the N0 faulty frames")
            } else {
                (b.value, "single-frame bound min_i P(|r_i| <= H)")
            };
            let missed_detection = metric(value, Kind::UpperBound, method, BOUND_ACCURACY);
            Ok(match ends {
                Ends::Both => {
                    let low = lower_point_of(p, &fault, &b, fa_lower, n);
                    let missed_detection = missed_detection.at_least(low.missed[0]);
                    with(false_alarm, missed_detection, Missed::Constant(value)).with_lower_point(low)
                }
                Ends::UpperOnly => with(false_alarm, missed_detection, Missed::Constant(value)),
            })
        }
    }
}

/// Both metrics worst case over an uncertainty grid: the missed detection
/// from the per-Δ bounds (or the interval cells), the false alarm from the
/// envelope (or, without one, the grid).
pub(crate) fn metrics_over(
    grid: &[PointData],
    bounds: &[MissBound],
    envelope: Option<&EnvelopeBound>,
    robust_missed: Option<&RobustMissBound>,
    threshold: f64,
    n: u64,
    ends: Ends,
) -> Result<FdiMetrics, CertifyError> {
    let mut worst_missed: Option<(f64, &PointData)> = None;
    let mut worst_fa: Option<(f64, &PointData)> = None;
    for (p, b) in grid.iter().zip(bounds) {
        if worst_missed.is_none_or(|(v, _)| b.value > v) {
            worst_missed = Some((b.value, p));
        }
        let fa = if n >= 2 {
            extended_sidak_bound(p.beta[0], p.beta[1], threshold, n)?
        } else {
            prob_outside(threshold, 0.0, p.beta[0].sqrt())
        };
        if worst_fa.is_none_or(|(v, _)| fa > v) {
            worst_fa = Some((fa, p));
        }
    }
    let (missed, at_missed) = worst_missed.expect("a grid has points");
    let (gridded, at_fa) = worst_fa.expect("a grid has points");
    // The worst case over Δ is at least the value at any Δ: the lower bounds at the two grid points
    // where the metrics' upper bounds are largest.
    let mut lower_points = Vec::new();
    if ends == Ends::Both {
        lower_points.push(lower_point(at_fa, threshold, n)?);
        if at_missed.delta != at_fa.delta {
            lower_points.push(lower_point(at_missed, threshold, n)?);
        }
    }
    let fa_lower = lower_points.iter().map(|l| l.false_alarm).fold(0.0, f64::max);
    let missed_lower = lower_points.iter().map(|l| l.missed[0]).fold(0.0, f64::max);
    let false_alarm = match envelope {
        Some(env) => {
            let test = Test { threshold, frames: n };
            let mut alpha = 0.0f64;
            for q in &env.boundary {
                alpha = alpha.max(extended_sidak_bound(q.beta0, q.beta1, test.threshold, test.frames)?);
            }
            metric(
                alpha,
                Kind::UpperBound,
                "spectral-envelope bound α_N^(2) over every Δ in the range (Hu & Seiler, worst-case false alarm, Sec. IV-B)",
                BOUND_ACCURACY.max(env.last_change),
            )
            .at_least(fa_lower)
        }
        None => metric(
            gridded,
            Kind::Estimate,
            "worst extended Sidak bound on the Δ grid (a grid is not a bound over Δ)",
            f64::NAN,
        )
        .at_least(fa_lower),
    };
    let (missed_detection, worst_missed_delta) = match robust_missed {
        Some(r) => (
            metric(
                r.value.max(missed),
                Kind::UpperBound,
                "half-space bound over every Δ in the range: interval fault response on Δ cells, envelope variance",
                BOUND_ACCURACY,
            )
            .at_least(missed_lower),
            vec![r.cell.0, r.cell.1],
        ),
        None => (
            metric(
                missed,
                Kind::Estimate,
                "worst of the per-Δ missed-detection upper bounds on the Δ grid (a grid is not a bound over Δ)",
                f64::NAN,
            )
            .at_least(missed_lower),
            at_missed.delta.clone(),
        ),
    };
    Ok(FdiMetrics {
        false_alarm,
        missed: Missed::Constant(missed_detection.value),
        missed_detection,
        gridded_missed: Some(missed),
        worst_missed_delta: Some(worst_missed_delta),
        worst_false_alarm_delta: Some(at_fa.delta.clone()),
        gridded_false_alarm: Some(gridded),
        lower_points,
    })
}
