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
//! activity of the last `window` steps only.  The older steps' part X of
//! the mean is bounded two ways, and each term takes the tighter:
//! - X lies in [Σ min(0, c_s), Σ max(0, c_s)] (c_s its terms), and since
//!   f(μ) = P(|r| > ε) for r ~ N(μ, Q) increases with |μ|, f's smallest and
//!   largest values over that interval bound the term: at the point of the
//!   interval nearest 0, and at the end farthest from it;
//! - given the fault on at τ and the window's first state, the older
//!   activity is a Markov bridge whose mean m and variance v of X are exact
//!   sums (`older_moments`), and Taylor's theorem with |f''| ≤ 2φ(1)/Q
//!   (f'' = [u φ(u) + w φ(w)]/Q with u, w the two standardised distances to
//!   ±ε, and |x φ(x)| ≤ φ(1)) puts E f(μ + X) within φ(1) v / Q of
//!   f(μ + m).
//!
//! The first is first order in the older terms c_s, the second order two, so
//! the second wins as soon as the older terms are small.  Both are rigorous
//! for any sign pattern of the Markov parameters and meet (the sums are
//! exact) at every step k ≤ window; with a stable filter their gap shrinks
//! geometrically as the window grows.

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
/// of the older steps in [lo, hi] with mean `mean` and variance `var`, with
/// probability `weight`.
#[derive(Debug, Clone, Copy)]
struct Term {
    weight: f64,
    known: f64,
    lo: f64,
    hi: f64,
    mean: f64,
    var: f64,
}

impl Term {
    /// A term with no older part.
    fn exact(weight: f64, known: f64) -> Self {
        Term { weight, known, lo: 0.0, hi: 0.0, mean: 0.0, var: 0.0 }
    }

    /// Merges `other`, whose known part and older range are this term's: the
    /// older part becomes the mixture of the two, with the mixture's mean and
    /// its variance by the law of total variance (the spread between the two
    /// means counts in it), so the moment bound still holds for the sum.
    fn absorb(&mut self, other: &Term) {
        let weight = self.weight + other.weight;
        if weight > 0.0 {
            let mean = (self.weight * self.mean + other.weight * other.mean) / weight;
            let spread = |t: &Term| t.weight * (t.var + (t.mean - mean).powi(2));
            self.var = (spread(self) + spread(other)) / weight;
            self.mean = mean;
        }
        self.weight = weight;
    }
}

/// The two-state chain of an intermittent fault: off with probability
/// `p_off` per step while on, back on with `p_on` while off.
#[derive(Debug, Clone, Copy)]
struct Chain {
    p_off: f64,
    p_on: f64,
}

impl Chain {
    /// π = p_on/(p_on + p_off), the long-run fraction of time on.
    fn stationary(&self) -> f64 {
        self.p_on / (self.p_on + self.p_off)
    }

    /// ρ = 1 − p_on − p_off, the chain's second eigenvalue.
    fn decay(&self) -> f64 {
        1.0 - self.p_on - self.p_off
    }

    /// P(state `to` at t + n | state `from` at t): with π = p_on/(p_on + p_off)
    /// and ρ = 1 − p_on − p_off, P(on | on) = π + (1 − π) ρⁿ, P(off | on) =
    /// (1 − π)(1 − ρⁿ), P(on | off) = π (1 − ρⁿ), P(off | off) = 1 − π + π ρⁿ;
    /// 1 − ρⁿ without cancellation when ρⁿ is near 1.
    fn transition(&self, n: usize, from_on: bool, to_on: bool) -> f64 {
        let (pi, rho) = (self.stationary(), self.decay());
        let power = rho.powi(n as i32);
        let one_minus = if power > 0.0 { -(n as f64 * rho.abs().ln()).exp_m1() } else { 1.0 - power };
        match (from_on, to_on) {
            (true, true) => pi + (1.0 - pi) * power,
            (true, false) => (1.0 - pi) * one_minus,
            (false, true) => pi * one_minus,
            (false, false) => (1.0 - pi) + pi * power,
        }
    }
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
                intermittent_terms(&contributions, weight, Chain { p_off, p_on }, window, &mut terms);
            }
            _ => terms.push(Term::exact(weight, contributions.iter().sum())),
        }
    }
    // Terms that shift the mean alike are one term (a fault on a direct
    // feed-through shifts it alike for every failure time and most patterns),
    // their older parts merged as a mixture.
    terms.sort_by(|a, b| a.known.total_cmp(&b.known).then(a.lo.total_cmp(&b.lo)).then(a.hi.total_cmp(&b.hi)));
    terms.dedup_by(|next, kept| {
        let same = (next.known, next.lo, next.hi) == (kept.known, kept.lo, kept.hi);
        if same {
            kept.absorb(next);
        }
        same
    });
    terms
}

/// The terms of one failure time of an intermittent fault: `contributions`
/// = c_τ, …, c_k; the activity of the last `window` of the steps after τ is
/// enumerated, the steps between unknown (bounded by their range and by
/// their moments given the window's first state).
fn intermittent_terms(contributions: &[f64], weight: f64, chain: Chain, window: usize, terms: &mut Vec<Term>) {
    let after = &contributions[1..];
    let free = after.len().saturating_sub(window);
    let (older, enumerated) = after.split_at(free);
    let lo: f64 = older.iter().map(|&c| c.min(0.0)).sum();
    let hi: f64 = older.iter().map(|&c| c.max(0.0)).sum();
    // P(active at the window's first step | active at τ): free + 1 transitions.
    let first_on = chain.transition(free + 1, true, true);
    if enumerated.is_empty() {
        terms.push(Term::exact(weight, contributions[0]));
        return;
    }
    let stay = [1.0 - chain.p_on, 1.0 - chain.p_off]; // P(same state next), indexed by active
    let mut walk = |first_active: bool, p_first: f64| {
        let (mean, var) = older_moments(older, chain, first_active);
        let start = Term { weight: weight * p_first, known: contributions[0], lo, hi, mean, var };
        let mut stack = vec![(0usize, first_active, start)];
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

/// The mean and variance of X = Σ_d a(d) c_d over the older steps d = 1…F
/// after τ (`older` = c_1 … c_F), given the fault on at τ and
/// `window_first_on` at step F + 1: a Markov bridge, with A_d = P(on at d |
/// on at 0) and B_d = P(state at F + 1 | on at d) / P(state at F + 1 | on at
/// 0), E a(d) = A_d B_d and E a(d) a(e) = A_d P(on at e | on at d) B_e for
/// d < e.  The double sum is O(F) through P(on at e | on at d) = π +
/// (1 − π) ρ^{e−d}.  The variance carries an allowance of 4 (F + 2) u (Σ|c_d|)²
/// (u = 2⁻⁵³) for the rounding of those sums, so it is never below the true
/// one by rounding.  (0, 0) for no older steps or a window state the chain
/// cannot reach.
fn older_moments(older: &[f64], chain: Chain, window_first_on: bool) -> (f64, f64) {
    let steps = older.len();
    let end = chain.transition(steps + 1, true, window_first_on);
    if steps == 0 || end <= 0.0 {
        return (0.0, 0.0);
    }
    let (pi, rho) = (chain.stationary(), chain.decay());
    let (mut mean, mut diagonal, mut squares, mut cross) = (0.0, 0.0, 0.0, 0.0);
    // Σ_{d<e} c_d A_d and Σ_{d<e} c_d A_d ρ^{e−d} at the current e.
    let (mut prefix, mut geometric) = (0.0, 0.0);
    for (i, &c) in older.iter().enumerate() {
        let d = i + 1;
        let a = chain.transition(d, true, true);
        let b = chain.transition(steps + 1 - d, true, window_first_on) / end;
        let m = a * b;
        cross += c * b * (pi * prefix + (1.0 - pi) * geometric);
        prefix += c * a;
        geometric = rho * (geometric + c * a);
        mean += c * m;
        diagonal += c * c * m * (1.0 - m);
        squares += c * c * m * m;
    }
    let absolute: f64 = older.iter().map(|c| c.abs()).sum();
    let rounding = 4.0 * (steps + 2) as f64 * f64::EPSILON * absolute * absolute;
    let var = diagonal + 2.0 * cross - (mean * mean - squares);
    (mean, var.max(0.0) + rounding)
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
    // sup |f''| of f(μ) = P(|N(μ, sd²)| > ε) and of 1 − f: 2 φ(1) / sd².
    let curvature = 2.0 * (-0.5f64).exp() / (2.0 * std::f64::consts::PI).sqrt() / (sd * sd);
    let mut combine = |t: Term| {
        let (a, b) = (base + t.known + t.lo, base + t.known + t.hi);
        let near = 0f64.clamp(a, b);
        let far = if a.abs() > b.abs() { a } else { b };
        let centre = base + t.known + t.mean;
        let spread = if t.var > 0.0 { 0.5 * curvature * t.var } else { 0.0 };
        for (sums, &e) in acc.iter_mut().zip(eps) {
            let (outside, inside) = (prob_outside(e, centre, sd), prob_inside(e, centre, sd));
            sums[0] += t.weight * prob_outside(e, near, sd).max(outside - spread);
            sums[1] += t.weight * prob_outside(e, far, sd).min(outside + spread);
            sums[2] += t.weight * prob_inside(e, far, sd).max(inside - spread);
            sums[3] += t.weight * prob_inside(e, near, sd).min(inside + spread);
        }
    };
    visit(per_component, &survival, 0, Term::exact(1.0, 0.0), false, &mut combine);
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
        // The components' older activities are independent: means and variances add.
        let next = Term {
            weight: acc.weight * t.weight,
            known: acc.known + t.known,
            lo: acc.lo + t.lo,
            hi: acc.hi + t.hi,
            mean: acc.mean + t.mean,
            var: acc.var + t.var,
        };
        visit(per_component, survival, i + 1, next, true, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two merged terms carry the mixture's weight, mean and variance:
    /// E X = Σ w m / Σ w, Var X = Σ w (v + m²) / Σ w − (E X)².
    #[test]
    fn merged_terms_are_the_mixture() {
        let mut kept = Term { weight: 0.3, known: 2.0, lo: -1.0, hi: 1.0, mean: 1.0, var: 0.5 };
        kept.absorb(&Term { weight: 0.1, mean: -1.0, var: 0.2, ..kept });
        assert!((kept.weight - 0.4).abs() < 1e-16 && (kept.mean - 0.5).abs() < 1e-15, "{kept:?}");
        assert!((kept.var - (1.425 - 0.25)).abs() < 1e-15, "{kept:?}");
        assert_eq!((kept.known, kept.lo, kept.hi), (2.0, -1.0, 1.0));
    }

    /// The bridge's moments against every on/off sequence of the older
    /// steps, each weighted by the chain's transitions from "on" at τ to the
    /// window's first state: the conditional mean and variance of Σ a(d) c_d
    /// by enumeration, for slow, fast and alternating chains (ρ of either
    /// sign) and both window states.
    #[test]
    fn the_older_moments_are_those_of_every_sequence() {
        let older = [0.7, -1.3, 0.4, 2.1, -0.2, 0.9, -0.6];
        for (p_off, p_on) in [(0.25, 0.5), (0.05, 0.02), (0.9, 0.8), (0.3, 0.0), (1.0, 0.6)] {
            let chain = Chain { p_off, p_on };
            let step = |from: bool, to: bool| match (from, to) {
                (true, true) => 1.0 - p_off,
                (true, false) => p_off,
                (false, true) => p_on,
                (false, false) => 1.0 - p_on,
            };
            for steps in 0..=older.len() {
                for first_on in [true, false] {
                    let (mut total, mut first, mut second) = (0.0, 0.0, 0.0);
                    for pattern in 0..(1u32 << steps) {
                        let active: Vec<bool> = (0..steps).map(|d| pattern >> d & 1 == 1).collect();
                        let mut weight = 1.0;
                        let mut previous = true;
                        for &a in &active {
                            weight *= step(previous, a);
                            previous = a;
                        }
                        weight *= step(previous, first_on);
                        let x: f64 = active.iter().zip(&older).map(|(&a, c)| if a { *c } else { 0.0 }).sum();
                        total += weight;
                        first += weight * x;
                        second += weight * x * x;
                    }
                    let (mean, var) = older_moments(&older[..steps], chain, first_on);
                    if total == 0.0 {
                        assert_eq!((mean, var), (0.0, 0.0));
                        continue;
                    }
                    assert!((total - chain.transition(steps + 1, true, first_on)).abs() < 1e-15);
                    let (want_mean, want_var) = (first / total, second / total - (first / total).powi(2));
                    let scale: f64 = older[..steps].iter().map(|c| c.abs()).sum::<f64>().max(1.0);
                    assert!(
                        (mean - want_mean).abs() < 1e-13 * scale,
                        "{p_off}, {p_on}, F = {steps}: {mean} vs {want_mean}"
                    );
                    assert!(var >= want_var - 1e-15 * scale * scale, "variance {var} below {want_var}");
                    assert!(
                        (var - want_var).abs() < 1e-12 * scale * scale,
                        "{p_off}, {p_on}, F = {steps}: {var} vs {want_var}"
                    );
                }
            }
        }
    }
}
