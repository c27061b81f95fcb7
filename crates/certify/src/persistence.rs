//! The m-consecutive persistence rule as the certification's decision: the
//! alarm goes off once |r| > H in m frames in a row (Wheeler et al. Sec. V
//! names such rules as the next step; `fdcert analyze` has them under the
//! fault chain).  Both FDI metrics of Hu & Seiler 2015 Sec. 2.2 for it:
//!
//! # Independent frames: exact
//! The current run of exceedances s ∈ {0, …, m−1} is a Markov chain: an
//! exceedance (probability p) moves s to s + 1, or to the alarm at s = m − 1;
//! a quiet frame (q) moves it to 0.  With d_t the run's law after t
//! fault-free frames without an alarm (d_0 = δ_0),
//!
//! F = Σ_{t=1}^{N} d_{t−1}(m−1) p_F, the mass that reaches the alarm;
//! M(k) = Σ_s d_{k−1}(s) g_0(s), with g_{N0}(s) = 1 and, backward over the N0
//! faulty frames, g_i(s) = q_i g_{i+1}(0) + p_i g_{i+1}(s+1) (no term at s + 1 = m),
//!
//! the probability that no alarm comes before frame k + N0 when the primary
//! fails at frame k (seed 002 eq. (5) with the rule in place of one frame).
//!
//! # Correlated frames: upper bounds
//! For a stationary residual with lag-one correlation ρ, let o = P(|r_1| > H,
//! |r_2| > H) and e = P(|r_1| <= H < |r_2|).  The first run to complete ends
//! at frame m, or at a frame j > m whose frame j − m is quiet, so
//! F <= o + (N − m) e; every run ending at j has two exceedances in a row, so
//! F <= (N − m + 1) o; and every alarm of the rule is an alarm of the
//! threshold test, so F is at most the threshold test's bound.  The smallest
//! of the three is reported.  A failure at frame k is missed only if no run
//! of m frames inside the N0 faulty frames is all exceedances, so for every
//! such window W, M(k) <= P(some frame of W quiet) <= Σ_{i∈W} P(|r_i| <= H) and
//! M(k) <= 1 − L_W with Hunter's lower bound L_W ([`all_outside_bounds`]).

use crate::error::CertifyError;
use crate::metrics::{FdiMetrics, Kind, LowerPoint, Metric, Missed, PointData, false_alarm_at, lower_point, metric};
use crate::residual::ResidualClass;
use fdcert_gauss::{CompensatedSum, all_outside_bounds, box_escape, prob_both_outside, prob_inside, prob_outside};

/// The most consecutive exceedances a rule may ask for.
pub const MAX_PERSISTENCE: usize = 1000;

/// Relative accuracy of each bivariate term of the correlated bounds.
const BOUND_ACCURACY: f64 = 1e-10;

/// Both metrics of the m-consecutive rule for one residual (no uncertainty).
pub(crate) fn persistence_metrics(p: &PointData, threshold: f64, n: u64, m: usize) -> Result<FdiMetrics, CertifyError> {
    let (false_alarm, missed_detection, missed, low) = match p.class {
        ResidualClass::Independent => {
            let (f, md, missed) = independent(p, threshold, n, m);
            (f, md, missed, None)
        }
        ResidualClass::FirstOrder | ResidualClass::General => correlated(p, threshold, n, m)?,
    };
    let metrics = FdiMetrics::of_one_residual(false_alarm, missed_detection, missed);
    Ok(match low {
        Some(low) => metrics.with_lower_point(low),
        None => metrics,
    })
}

/// The quiet probability of a frame with exceedance probability `p`:
/// 1 − p where that is accurate (p <= 1/2), else computed directly.
fn quiet(p: f64, threshold: f64, mean: f64, sd: f64) -> f64 {
    if p <= 0.5 { 1.0 - p } else { prob_inside(threshold, mean, sd) }
}

fn independent(p: &PointData, threshold: f64, n: u64, m: usize) -> (Metric, Metric, Missed) {
    let sd = p.beta[0].sqrt();
    let p_f = prob_outside(threshold, 0.0, sd);
    let q_f = quiet(p_f, threshold, 0.0, sd);
    // g_0 by the backward recursion over the faulty frames.
    let mut g = vec![1.0; m];
    for &mean in p.means.iter().rev() {
        let p_d = prob_outside(threshold, mean, sd);
        let q_d = quiet(p_d, threshold, mean, sd);
        let stay = g[0];
        g = (0..m).map(|s| q_d * stay + if s + 1 < m { p_d * g[s + 1] } else { 0.0 }).collect();
    }
    let mut law = vec![0.0; m];
    law[0] = 1.0;
    let mut alarms = CompensatedSum::default();
    let mut table = Vec::with_capacity(n as usize);
    for _ in 0..n {
        table.push(law.iter().zip(&g).map(|(d, g)| d * g).sum::<f64>());
        alarms.add(law[m - 1] * p_f);
        let rest: f64 = law.iter().sum();
        law.rotate_right(1);
        law[0] = rest * q_f;
        law[1..].iter_mut().for_each(|d| *d *= p_f);
    }
    // Each frame multiplies every state's mass by a factor with relative error at most
    // 1e-13 (faulty frames), or 1e-13 p_F / q_F + 2⁻⁵³ (the quiet factor 1 − p_F), plus two roundings.
    let u = f64::EPSILON / 2.0;
    let rel_error = 1e-13
        + n as f64 * (1e-13 * p_f / q_f + 3.0 * u)
        + p.means.len() as f64 * (1e-13 + 2.0 * u)
        + (m as f64 + 1.0) * u;
    let false_alarm = metric(
        alarms.value().min(1.0),
        Kind::Exact,
        &format!("independent frames, {m} exceedances in a row: the run length's Markov chain over N frames"),
        rel_error,
    );
    let missed_detection = metric(
        table[0],
        Kind::Exact,
        &format!("independent frames, {m} exceedances in a row: the run length's chain through the N0 faulty frames"),
        rel_error,
    );
    (false_alarm, missed_detection, Missed::Table(table))
}

type Correlated = (Metric, Metric, Missed, Option<LowerPoint>);

fn correlated(p: &PointData, threshold: f64, n: u64, m: usize) -> Result<Correlated, CertifyError> {
    let sd = p.beta[0].sqrt();
    let rho = (p.beta[1] / p.beta[0]).clamp(-1.0, 1.0);
    let frame = [threshold, 0.0, sd];
    let both = prob_both_outside(frame, frame, rho);
    let escape = box_escape(threshold / sd, rho);
    let runs = (n + 1).saturating_sub(m as u64) as f64;
    // The threshold test's bound (for a first-order residual its general bound, not the exact value).
    let threshold_test = false_alarm_at(&PointData { class: ResidualClass::General, ..p.clone() }, threshold, n)?;
    let candidates = [
        (threshold_test.value, threshold_test.method.clone()),
        (runs * both, "every run has two exceedances in a row: (N − m + 1) P(|r_1| > H, |r_2| > H)".to_string()),
        (
            both + (runs - 1.0).max(0.0) * escape,
            "the first run ends at frame m or after a quiet frame: o + (N − m) P(|r_1| <= H < |r_2|)".to_string(),
        ),
    ];
    let (value, method) =
        candidates.into_iter().fold((f64::INFINITY, String::new()), |b, c| if c.0 < b.0 { c } else { b });
    let sds = vec![sd; m];
    let eps = vec![threshold; m];
    let rhos = vec![rho; m.saturating_sub(1)];
    // No alarm of the threshold test is none of the rule's, so the test's lower bounds on the
    // missed detection hold for the rule; an alarm is certain once frames 1..m all exceed H.
    let mut low = lower_point(p, threshold, n)?;
    let false_alarm = if (n as usize) < m {
        low.false_alarm = 0.0;
        metric(0.0, Kind::Exact, "fewer than m frames: no run", 0.0)
    } else {
        low.false_alarm = all_outside_bounds(&vec![0.0; m], &sds, &eps, &rhos).0.max(0.0);
        metric(
            value.min(1.0),
            Kind::UpperBound,
            &format!("{m} exceedances in a row, correlated frames: {method}"),
            BOUND_ACCURACY,
        )
        .at_least(low.false_alarm)
    };
    let miss = p
        .means
        .windows(m)
        .map(|w| {
            let union: f64 = w.iter().map(|&mu| prob_inside(threshold, mu, sd)).sum();
            let (lower, _) = all_outside_bounds(w, &sds, &eps, &rhos);
            union.min(1.0 - lower)
        })
        .fold(1.0f64, f64::min);
    let missed_detection = metric(
        miss,
        Kind::UpperBound,
        &format!(
            "{m} exceedances in a row, correlated frames: the best window of the N0 faulty frames, \
             min(Σ P(|r_i| <= H), 1 − Hunter's lower bound)"
        ),
        BOUND_ACCURACY,
    )
    .at_least(low.missed[0]);
    Ok((false_alarm, missed_detection, Missed::Constant(miss), Some(low)))
}
