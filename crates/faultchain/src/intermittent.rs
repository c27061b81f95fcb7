//! Intermittent faults: a failed component whose fault signal switches on and
//! off by its own two-state Markov chain ([`Activity::Intermittent`]; Hu and
//! Seiler, Sec. 6, name them as what the A380 duplex needs).
//!
//! Given the failure times and the on/off sequences, the residual is Gaussian
//! with the fault-free variance Q_k and a mean that superposes the fault
//! inputs through the Markov parameters of eq. (11):
//!
//!   r̄_k = r̂_k + Σ_i Σ_{s=τ_i}^{k} a_i(s) M(k, s) λ_i(s − τ_i),
//!   M(k, s) = C_k Φ(k, s+1) B_{f,s} (s < k),  M(k, k) = D_{f,k},
//!
//! a_i(s) ∈ {0, 1} the activity.  Summing eqs. (5)-(6) over every on/off
//! sequence costs 2^(k−τ) per failure time, so the sum enumerates the
//! activity of the last `window` steps only.  The older steps' part of the
//! mean is then known to lie in [Σ min(0, c_s), Σ max(0, c_s)] (c_s its
//! terms), and since P(|r| > ε) for r ~ N(μ, Q) increases with |μ|, its
//! smallest and largest values over that interval bound each term: at the
//! point of the interval nearest 0, and at the end farthest from it.  The
//! bounds are rigorous for any sign pattern of the Markov parameters and
//! meet (the sums are exact) at every step k ≤ window; with a stable filter
//! their gap shrinks geometrically as the window grows.

use crate::error::FaultChainError;
use crate::metrics::{Algorithm, Analysis, p_h1, reported_steps, series, step_metrics};
use crate::model::{Activity, Detector, FaultComponent, Threshold};
use crate::response::nominal;
use fdcert_gauss::{prob_inside, prob_outside};
use fdcert_linsys::Dynamics;
use rayon::prelude::*;

/// The longest activity window [`analyze_intermittent`] enumerates (2^20
/// on/off patterns per failure time).
pub const MAX_ACTIVITY_WINDOW: usize = 20;

/// The most (failure-time, pattern) combinations of all components one step
/// may sum (ℓ ≥ 2 multiplies the components' term counts, after terms that
/// shift the mean alike are merged).
pub const MAX_INTERMITTENT_TERMS: f64 = 1e9;

/// The most terms one component may make at one step before merging (2^25:
/// 1 GiB).
const MAX_COMPONENT_TERMS: f64 = 33_554_432.0;

/// The part of the fault-shifted mean one failure time and one activity
/// pattern of the window contribute: `known` exactly, plus an unknown part
/// of the older steps in [lo, hi], with probability `weight`.
#[derive(Debug, Clone, Copy)]
struct Term {
    weight: f64,
    known: f64,
    lo: f64,
    hi: f64,
}

/// Seed 000's metrics P^TN … P^F (eqs. (3)-(8)) at the steps `at` (every
/// step when empty) for components any of which may be intermittent, the
/// activity of the last `window` steps enumerated and the older activity
/// bounded (module docs).  Each reported P^FN and P^TP is the midpoint of
/// its bounds and [`crate::StepMetrics::error_bound`] is half their gap; the
/// healthy metrics P^TN, P^FP, P^F are exact (no fault is present before a
/// failure).  A component counts as failed (H_1) from its failure on, dormant
/// or not: an alarm while its fault is dormant is a true positive.  Threshold
/// tests only.
///
/// # Errors
/// Those of [`Detector::check`]; no components; `window` outside
/// 1..=[`MAX_ACTIVITY_WINDOW`]; a step beyond the horizon or steps not
/// increasing; more than 2^25 terms of one component or
/// [`MAX_INTERMITTENT_TERMS`] combinations at a step.
///
/// # Accuracy
/// Exact sums (relative error below 1e-12, as [`crate::analyze`]) at every
/// step k ≤ `window` and wherever every component is permanent; elsewhere the
/// true metric lies within `error_bound` of the value (tests/intermittent.rs
/// checks both against every on/off sequence enumerated and simulated, and
/// against a Monte Carlo simulation).
///
/// # Examples
/// ```
/// use fdcert_faultchain::{Activity, Detector, FailureLaw, FaultComponent, FaultSignal, Threshold, analyze_intermittent};
/// use fdcert_linsys::{StateSpace, faer::Mat};
/// // r_k = 0.5 r_{k-1} + v_k + f_k: a first-order filter, one noise input, one fault input.
/// let sys = StateSpace::new(
///     Mat::from_fn(1, 1, |_, _| 0.5).as_ref(),
///     Mat::from_fn(1, 2, |_, _| 0.5).as_ref(),
///     Mat::from_fn(1, 1, |_, _| 1.0).as_ref(),
///     Mat::from_fn(1, 2, |_, _| 1.0).as_ref(),
///     1.0,
/// ).unwrap();
/// let det = Detector { system: &sys, known: 0..0, noise: 0..1, fault: 1..2, x0: vec![0.0], known_input: Mat::zeros(0, 41) };
/// let sensor = FaultComponent {
///     name: "sensor".into(),
///     law: FailureLaw::geometric(0.01).unwrap(),
///     signal: FaultSignal::Bias(vec![3.0]),
///     activity: Activity::Intermittent { p_off: 0.3, p_on: 0.2 },
/// };
/// let a = analyze_intermittent(&det, &[sensor], &[Threshold::Constant(2.5)], &[40], 10).unwrap();
/// let m = a.thresholds[0].steps[0];
/// assert!(m.error_bound < 1e-3 * m.p_tp);
/// ```
///
/// [ref: seed000 eqs. (3)-(8); beyond]
pub fn analyze_intermittent<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    at: &[usize],
    window: usize,
) -> Result<Analysis, FaultChainError> {
    det.check(comps, thresholds)?;
    if comps.is_empty() {
        return Err(FaultChainError::Dimension { what: "fault components", expected: 1, found: 0 });
    }
    if !(1..=MAX_ACTIVITY_WINDOW).contains(&window) {
        return Err(FaultChainError::InvalidParameter {
            name: "activity window",
            value: window as f64,
            expected: "between 1 and 20 steps",
        });
    }
    let steps = reported_steps(det.horizon(), at)?;
    let last = *steps.last().expect("non-empty");
    for &k in &steps {
        if let Some(c) = comps.iter().find(|c| term_count(c, k, window) > MAX_COMPONENT_TERMS) {
            return Err(FaultChainError::Unsupported(format!(
                "component {:?} would make {:.2e} failure-time and activity terms at step {k} (at most 2^25): \
                 shorten the activity window or the horizon",
                c.name,
                term_count(c, k, window)
            )));
        }
    }
    let nom = nominal(det, last)?;
    let markov = markov_parameters(det, &steps)?;
    let out: Vec<_> = steps
        .par_iter()
        .zip(markov.par_iter())
        .map(|(&k, rows)| {
            let eps: Vec<f64> = thresholds.iter().map(|t| t.at(k)).collect();
            let per_component: Vec<Vec<Term>> = comps.iter().map(|c| component_terms(c, k, rows, window)).collect();
            let combinations: f64 = per_component.iter().map(|t| 1.0 + t.len() as f64).product();
            if combinations > MAX_INTERMITTENT_TERMS {
                return Err(FaultChainError::Unsupported(format!(
                    "step {k} would sum {combinations:.2e} failure-time and activity combinations (at most 1e9): \
                     shorten the activity window or the horizon"
                )));
            }
            let healthy: f64 = comps.iter().map(|c| c.law.survival(k)).product();
            let failed = failed_sums(&per_component, comps, k, &eps, nom.mean[k], nom.sd[k]);
            Ok(step_metrics(&eps, nom.mean[k], nom.sd[k], healthy, &failed, p_h1(comps, k)))
        })
        .collect::<Result<_, FaultChainError>>()?;
    Ok(Analysis {
        mean: steps.iter().map(|&k| nom.mean[k]).collect(),
        std: steps.iter().map(|&k| nom.sd[k]).collect(),
        p_h1: steps.iter().map(|&k| p_h1(comps, k)).collect(),
        thresholds: series(thresholds, &out),
        k: steps,
        algorithm: Algorithm::Superposition,
    })
}

/// How many terms [`component_terms`] makes for `c` at step k.
fn term_count(c: &FaultComponent, k: usize, window: usize) -> f64 {
    match c.activity {
        Activity::Intermittent { p_off, .. } if p_off > 0.0 => {
            (1..=k).map(|tau| 2f64.powi((k - tau).min(window) as i32)).sum()
        }
        _ => k as f64,
    }
}

/// M(k, s) for s = 0..=k at every reported k: `rows[r][s]` is the 1 × f row
/// of the residual at steps[r] per unit fault input at step s, formed by
/// running Φ(k, s+1) B_{f,s} forward for every s at once.
fn markov_parameters<D: Dynamics>(
    det: &Detector<'_, D>,
    steps: &[usize],
) -> Result<Vec<Vec<Vec<f64>>>, FaultChainError> {
    let (n, f) = (det.system.n_states(), det.fault.len());
    let last = *steps.last().expect("non-empty");
    // columns[s] = Φ(k, s+1) B_{f,s}, n × f row-major, for s < k.
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(last + 1);
    let mut out = Vec::with_capacity(steps.len());
    let mut next_report = steps.iter().peekable();
    for k in 0..=last {
        let s = det.system.step(k)?;
        if next_report.peek() == Some(&&k) {
            next_report.next();
            let mut rows: Vec<Vec<f64>> = columns
                .iter()
                .map(|col| (0..f).map(|j| (0..n).map(|i| s.c[(0, i)] * col[i * f + j]).sum()).collect())
                .collect();
            rows.push(det.fault.clone().map(|c| s.d[(0, c)]).collect());
            out.push(rows);
        }
        if k == last {
            break;
        }
        for col in &mut columns {
            let advanced: Vec<f64> =
                (0..n * f).map(|idx| (0..n).map(|l| s.a[(idx / f, l)] * col[l * f + idx % f]).sum()).collect();
            *col = advanced;
        }
        columns.push((0..n * f).map(|idx| s.b[(idx / f, det.fault.start + idx % f)]).collect());
    }
    Ok(out)
}

/// The terms of one component at step k: one per failure time τ ≤ k for a
/// permanent fault; for an intermittent one, one per τ and activity pattern
/// of the steps after τ within the window, the failure step itself active.
fn component_terms(c: &FaultComponent, k: usize, rows: &[Vec<f64>], window: usize) -> Vec<Term> {
    let mut lam = vec![0.0; c.signal.dim()];
    let mut terms = Vec::new();
    for tau in 1..=k {
        let weight = c.law.at(tau);
        if weight == 0.0 {
            continue;
        }
        // c_s = M(k, s) λ(s − τ), s = τ..=k.
        let contributions: Vec<f64> = (tau..=k)
            .map(|s| {
                c.signal.value_into(s - tau, &mut lam);
                rows[s].iter().zip(&lam).map(|(m, l)| m * l).sum()
            })
            .collect();
        match c.activity {
            Activity::Intermittent { p_off, p_on } if p_off > 0.0 => {
                intermittent_terms(&contributions, weight, p_off, p_on, window, &mut terms);
            }
            _ => terms.push(Term { weight, known: contributions.iter().sum(), lo: 0.0, hi: 0.0 }),
        }
    }
    // Terms that shift the mean alike are one term (a fault on a direct
    // feed-through shifts it alike for every failure time and most patterns).
    terms.sort_by(|a, b| a.known.total_cmp(&b.known).then(a.lo.total_cmp(&b.lo)).then(a.hi.total_cmp(&b.hi)));
    terms.dedup_by(|next, kept| {
        let same = (next.known, next.lo, next.hi) == (kept.known, kept.lo, kept.hi);
        if same {
            kept.weight += next.weight;
        }
        same
    });
    terms
}

/// The terms of one failure time of an intermittent fault: `contributions`
/// = c_τ, …, c_k; the activity of the last `window` of the steps after τ is
/// enumerated, the steps between unknown (bounded).
fn intermittent_terms(contributions: &[f64], weight: f64, p_off: f64, p_on: f64, window: usize, terms: &mut Vec<Term>) {
    let after = &contributions[1..];
    let free = after.len().saturating_sub(window);
    let (older, enumerated) = after.split_at(free);
    let lo: f64 = older.iter().map(|&c| c.min(0.0)).sum();
    let hi: f64 = older.iter().map(|&c| c.max(0.0)).sum();
    // P(active at the window's first step | active at τ): free + 1 transitions.
    let stationary = p_on / (p_on + p_off);
    let decay = (1.0 - p_on - p_off).powi(free as i32 + 1);
    let first_on = stationary + (1.0 - stationary) * decay;
    let start = Term { weight, known: contributions[0], lo, hi };
    if enumerated.is_empty() {
        terms.push(start);
        return;
    }
    let stay = [1.0 - p_on, 1.0 - p_off]; // P(same state next), indexed by active
    let mut walk = |first_active: bool, p_first: f64| {
        let mut stack = vec![(0usize, first_active, Term { weight: weight * p_first, ..start })];
        while let Some((j, active, mut t)) = stack.pop() {
            if active {
                t.known += enumerated[j];
            }
            if j + 1 == enumerated.len() {
                if t.weight > 0.0 {
                    terms.push(t);
                }
                continue;
            }
            let p_stay = stay[usize::from(active)];
            stack.push((j + 1, !active, Term { weight: t.weight * (1.0 - p_stay), ..t }));
            stack.push((j + 1, active, Term { weight: t.weight * p_stay, ..t }));
        }
    };
    walk(true, first_on);
    walk(false, 1.0 - first_on);
}

/// [TP, FN, error bound] per threshold over every combination of the
/// components' terms in which at least one has failed (the healthy
/// combination is the fault-free term of [`step_metrics`]).
fn failed_sums(
    per_component: &[Vec<Term>],
    comps: &[FaultComponent],
    k: usize,
    eps: &[f64],
    base: f64,
    sd: f64,
) -> Vec<[f64; 3]> {
    // [TP low, TP high, FN low, FN high] per threshold.
    let mut acc = vec![[0.0f64; 4]; eps.len()];
    let survival: Vec<f64> = comps.iter().map(|c| c.law.survival(k)).collect();
    let mut combine = |t: Term| {
        let (a, b) = (base + t.known + t.lo, base + t.known + t.hi);
        let near = 0f64.clamp(a, b);
        let far = if a.abs() > b.abs() { a } else { b };
        for (sums, &e) in acc.iter_mut().zip(eps) {
            sums[0] += t.weight * prob_outside(e, near, sd);
            sums[1] += t.weight * prob_outside(e, far, sd);
            sums[2] += t.weight * prob_inside(e, far, sd);
            sums[3] += t.weight * prob_inside(e, near, sd);
        }
    };
    visit(per_component, &survival, 0, Term { weight: 1.0, known: 0.0, lo: 0.0, hi: 0.0 }, false, &mut combine);
    acc.iter()
        .map(|&[tp_lo, tp_hi, fn_lo, fn_hi]| {
            let bound = 0.5 * (tp_hi - tp_lo).max(fn_hi - fn_lo);
            [0.5 * (tp_lo + tp_hi), 0.5 * (fn_lo + fn_hi), bound]
        })
        .collect()
}

/// Depth-first over the components: each either not failed by k (weight
/// P(τ > k), no contribution) or one of its terms.
fn visit(
    per_component: &[Vec<Term>],
    survival: &[f64],
    i: usize,
    acc: Term,
    any_failed: bool,
    out: &mut impl FnMut(Term),
) {
    if i == per_component.len() {
        if any_failed {
            out(acc);
        }
        return;
    }
    if survival[i] > 0.0 {
        visit(per_component, survival, i + 1, Term { weight: acc.weight * survival[i], ..acc }, any_failed, out);
    }
    for t in &per_component[i] {
        let next =
            Term { weight: acc.weight * t.weight, known: acc.known + t.known, lo: acc.lo + t.lo, hi: acc.hi + t.hi };
        visit(per_component, survival, i + 1, next, true, out);
    }
}
