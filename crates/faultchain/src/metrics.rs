//! The time-varying metrics of seed 000 eqs. (3)-(8) as exact sums over the
//! failure-time tuples of ℓ fail-permanent components (Sec. III-A: O(k^ℓ)
//! sequences at step k), each term a tail-accurate normal interval
//! probability, so P^FN and P^TP keep their relative accuracy when tiny.

use crate::error::FaultChainError;
use crate::model::{Detector, FaultComponent, Threshold, require_permanent};
use crate::oracle;
use crate::response::{Nominal, Responses, is_time_invariant, nominal};
use crate::shard::Shard;
use fdcert_gauss::{BRACKET_ROUNDING, Bracket, norm_isf, norm_sf, prob_inside, prob_outside, threshold_sums};
use fdcert_linsys::Dynamics;
use rayon::prelude::*;

/// Which algorithm of seed 000 Table I computes the sums.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Shift for an LTI system, superposition otherwise.
    Auto,
    /// Every mode sequence of the general Markov chain on the 2^ℓ modes,
    /// zero-probability ones included, each simulated (O(m^{k+1}); a
    /// brute-force oracle for small horizons; geometric laws only).
    GeneralChain,
    /// Every failure-time tuple of the restricted chain, each simulated from
    /// k = 0 (O(k^ℓ) simulations at step k).
    Restricted,
    /// Superposition of per-(component, failure time) responses (LTV; O(ℓk) running states).
    Superposition,
    /// Shifted copies of one response per component (LTI only; O(ℓ) simulations).
    Shift,
}

impl Algorithm {
    /// The spec's name of the algorithm (`auto`, `general-chain`, `restricted`, `superposition`, `shift`).
    ///
    /// [ref: support]
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Auto => "auto",
            Algorithm::GeneralChain => "general-chain",
            Algorithm::Restricted => "restricted",
            Algorithm::Superposition => "superposition",
            Algorithm::Shift => "shift",
        }
    }
}

/// Exact sums, or sums with a rigorous error bound at a tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Precision {
    /// Every term evaluated (the default).
    Exact,
    /// Terms whose mean lies more than c standard deviations from both ±ε are
    /// counted as certain (P = 0 or 1) without evaluation, and with ℓ >= 2 the
    /// last component's sum is interpolated over the other components'
    /// summed response; c and the interpolation grid are chosen at each step so
    /// that the total error of P^FN and of P^TP is at most `tol` (absolute).
    /// The bound actually incurred is reported per step.
    Bounded {
        /// Absolute bound on the error of every metric.
        tol: f64,
    },
}

/// The smallest tolerance of [`Precision::Bounded`]: every metric, a
/// probability up to 1, is evaluated with a relative error below 1e-12 (see
/// [`analyze`]'s accuracy), so no smaller absolute bound can be honoured.
pub const MIN_TOLERANCE: f64 = 1e-12;

/// How [`analyze`] runs.
#[derive(Clone, Copy)]
pub struct AnalysisOptions<'p> {
    /// Which algorithm of Table I.
    pub algorithm: Algorithm,
    /// Exact or bounded sums.
    pub precision: Precision,
    /// Called with (steps done, steps total) after each step.
    pub progress: Option<&'p (dyn Fn(usize, usize) + Sync)>,
}

impl Default for AnalysisOptions<'_> {
    fn default() -> Self {
        AnalysisOptions { algorithm: Algorithm::Auto, precision: Precision::Exact, progress: None }
    }
}

impl std::fmt::Debug for AnalysisOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("AnalysisOptions")
            .field("algorithm", &self.algorithm)
            .field("precision", &self.precision)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// The c with 2 Q(c) P(H_1) = tol/2 ([`norm_isf`], whose Q(c) is at most
/// its argument), so that skipping every term beyond c standard deviations
/// costs at most half the tolerance (the interpolation of
/// [`interpolated_parts`] may take the rest).
fn cutoff_for(tol: f64, p_h1: f64) -> Cutoff {
    let target = if p_h1 > 0.0 { 0.5 * tol / (2.0 * p_h1) } else { 1.0 };
    if target >= 0.5 {
        return Cutoff { sigmas: 0.0, per_weight: 1.0, tol };
    }
    // A target that underflowed to 0 skips nothing the doubles can hold: 40 σ.
    let sigmas = norm_isf(target).unwrap_or(40.0);
    Cutoff { sigmas, per_weight: 2.0 * norm_sf(sigmas), tol }
}

/// The metrics at one step k for one threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepMetrics {
    /// P^TN_k, eq. (3).
    pub p_tn: f64,
    /// P^FP_k, eq. (4).
    pub p_fp: f64,
    /// P^FN_k, eq. (5).
    pub p_fn: f64,
    /// P^TP_k, eq. (6).
    pub p_tp: f64,
    /// P^D_k = P^TP/(P^FN + P^TP), eq. (7); `None` while P(H_1,k) = 0 (k = 0).
    pub p_d: Option<f64>,
    /// P^F_k = P^FP/(P^TN + P^FP), eq. (8).
    pub p_f: f64,
    /// A rigorous bound on |error| of P^FN and of P^TP from what the bounded
    /// mode skipped or interpolated, or half the width of a decision rule's
    /// bounds (0 when exact); P^D's bound is this over P(H_1,k).
    pub error_bound: f64,
    /// A rigorous bound on |error| of P^TN and of P^FP (a decision rule's
    /// bounds on a correlated residual; 0 otherwise); P^F's is this over
    /// P(H_0,k).
    pub healthy_error_bound: f64,
}

/// Rigorous brackets on the six metrics of one step ([`StepMetrics::brackets`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricBrackets {
    /// P^TN_k.
    pub p_tn: Bracket,
    /// P^FP_k.
    pub p_fp: Bracket,
    /// P^FN_k.
    pub p_fn: Bracket,
    /// P^TP_k.
    pub p_tp: Bracket,
    /// P^D_k; `None` while P(H_1,k) = 0.
    pub p_d: Option<Bracket>,
    /// P^F_k.
    pub p_f: Bracket,
}

impl StepMetrics {
    /// Whether every metric is exact (no error bound).
    ///
    /// [ref: support]
    pub fn is_exact(&self) -> bool {
        self.error_bound == 0.0 && self.healthy_error_bound == 0.0
    }

    /// The brackets the error bounds put on the metrics, given P(H_1,k) =
    /// `p_h1` of the step ([`Analysis::p_h1`]): the joint metrics within
    /// their bounds and below P(H_1,k) or P(H_0,k); P^D = P^TP / P(H_1,k)
    /// (eq. (7)) and P^F = P^FP / P(H_0,k) (eq. (8)) from the joint
    /// brackets, dividing the upper end by a lower bound on the probability
    /// of the hypothesis and the lower end by an upper bound (P(H_1,k) to
    /// [`BRACKET_ROUNDING`] relative, P(H_0,k) = 1 − P(H_1,k) to that and
    /// four units of 1's last place).  P^F of a plain threshold test is
    /// computed directly (its error bound is 0), so it keeps its value.
    ///
    /// # Accuracy
    /// The ends carry [`BRACKET_ROUNDING`] of the value for the sums'
    /// rounding; tests/intermittent.rs and tests/decision.rs check every
    /// bracket against an enumeration of every on/off sequence and against
    /// Monte Carlo intervals.
    ///
    /// [ref: seed000 eqs. (3)-(8); beyond]
    pub fn brackets(&self, p_h1: f64) -> MetricBrackets {
        let p_h0 = 1.0 - p_h1;
        let (h1_low, h1_high) = (p_h1 * (1.0 - BRACKET_ROUNDING), p_h1 * (1.0 + BRACKET_ROUNDING));
        let slack = BRACKET_ROUNDING * p_h0 + 4.0 * f64::EPSILON;
        let (h0_low, h0_high) = (p_h0 - slack, p_h0 + slack);
        let healthy = |v: f64| Bracket::around(v, self.healthy_error_bound).within(h0_high);
        let failed = |v: f64| Bracket::around(v, self.error_bound).within(h1_high);
        let (p_fp, p_tp) = (healthy(self.p_fp), failed(self.p_tp));
        MetricBrackets {
            p_tn: healthy(self.p_tn),
            p_fp,
            p_fn: failed(self.p_fn),
            p_tp,
            p_d: self.p_d.map(|_| p_tp.divided_by(h1_low, h1_high)),
            p_f: if self.healthy_error_bound == 0.0 {
                Bracket::around(self.p_f, 0.0)
            } else {
                p_fp.divided_by(h0_low, h0_high)
            },
        }
    }
}

/// The metric series of one threshold.
#[derive(Debug, Clone, PartialEq)]
pub struct ThresholdSeries {
    /// The threshold.
    pub threshold: Threshold,
    /// One entry per analysed step.
    pub steps: Vec<StepMetrics>,
}

/// The result of an analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The analysed steps.
    pub k: Vec<usize>,
    /// Fault-free residual mean r̂_k.
    pub mean: Vec<f64>,
    /// Residual standard deviation sqrt(Q_k).
    pub std: Vec<f64>,
    /// P(H_1,k), the probability that some component has failed by k.
    pub p_h1: Vec<f64>,
    /// One series per threshold, in the order given.
    pub thresholds: Vec<ThresholdSeries>,
    /// The algorithm that ran (never `Auto`).
    pub algorithm: Algorithm,
}

/// What the per-step sum needs at step k.
pub(crate) struct StepData<'a> {
    pub k: usize,
    pub base: f64,
    pub sd: f64,
    pub eps: &'a [f64],
    /// resp[i][τ-1] = g_i(k, τ).
    pub resp: &'a [Vec<f64>],
    /// pmf[i][τ-1] = P(τ_i = τ).
    pub pmf: &'a [&'a [f64]],
    /// P(τ_i > k).
    pub survival: &'a [f64],
    /// Bounded mode: terms whose mean is more than `cutoff` standard deviations
    /// from both thresholds ±ε are counted as 0 or 1 without evaluation.
    pub cutoff: Option<Cutoff>,
}

/// The bounded mode's skipping rule at one step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cutoff {
    /// c: distance from ±ε, in standard deviations, beyond which a term is not evaluated.
    pub sigmas: f64,
    /// 2 Q(c): the largest error one skipped term of unit weight can make.
    pub per_weight: f64,
    /// The step's whole tolerance (the cutoff spends half of it).
    pub tol: f64,
}

/// The last component's responses at step k sorted, with their weights and
/// prefix sums, so that a bounded-mode leaf finds the far terms by bisection.
pub(crate) struct SortedLeaf {
    g: Vec<f64>,
    w: Vec<f64>,
    prefix: Vec<f64>,
}

impl SortedLeaf {
    pub(crate) fn new(resp: &[f64], pmf: &[f64]) -> Self {
        let mut idx: Vec<usize> = (0..resp.len()).collect();
        idx.sort_by(|&a, &b| resp[a].total_cmp(&resp[b]).then(a.cmp(&b)));
        let g: Vec<f64> = idx.iter().map(|&i| resp[i]).collect();
        let w: Vec<f64> = idx.iter().map(|&i| pmf[i]).collect();
        let mut prefix = Vec::with_capacity(w.len() + 1);
        prefix.push(0.0);
        let mut acc = 0.0;
        for &x in &w {
            acc += x;
            prefix.push(acc);
        }
        SortedLeaf { g, w, prefix }
    }

    fn index(&self, x: f64) -> usize {
        self.g.partition_point(|&v| v < x)
    }

    fn weight(&self, a: usize, b: usize) -> f64 {
        if b > a { self.prefix[b] - self.prefix[a] } else { 0.0 }
    }
}

impl StepData<'_> {
    /// Option o of component i (0 = healthy at k, o >= 1 = failed at τ = o)
    /// under a combination of weight `prob`: its weight, the response it adds,
    /// and whether some component has failed.
    #[inline]
    fn option(&self, i: usize, o: usize, prob: f64, any_failed: bool) -> (f64, f64, bool) {
        if o == 0 {
            (prob * self.survival[i], 0.0, any_failed)
        } else {
            (prob * self.pmf[i][o - 1], self.resp[i][o - 1], true)
        }
    }
}

/// Options of component 0 per parallel task.
pub(crate) const CHUNK: usize = 256;

/// Adds `p` into `total`, elementwise.
fn add_into(total: &mut [[f64; 3]], p: &[[f64; 3]]) {
    for (t, v) in total.iter_mut().zip(p) {
        for (a, b) in t.iter_mut().zip(v) {
            *a += b;
        }
    }
}

/// The failed-tuple sums of one step as the parts they are added from: the
/// terms outside the chunked sum (`base`, only where bounded mode
/// interpolates), and the partial sum of each fixed chunk of component 0's
/// options.  A shard holds the chunks of its range; [`StepParts::total`]
/// adds them in chunk order, so any split gives the same bits.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct StepParts {
    pub base: Option<Vec<[f64; 3]>>,
    pub first_chunk: usize,
    pub total_chunks: usize,
    pub chunks: Vec<Vec<[f64; 3]>>,
}

impl StepParts {
    /// base + (((0 + c_0) + c_1) + …), per threshold: (TP, FN, error bound).
    pub(crate) fn total<'a>(
        base: Option<&[[f64; 3]]>,
        chunks: impl IntoIterator<Item = &'a [[f64; 3]]>,
        thresholds: usize,
    ) -> Vec<[f64; 3]> {
        let mut streamed = vec![[0.0; 3]; thresholds];
        for c in chunks {
            add_into(&mut streamed, c);
        }
        match base {
            None => streamed,
            Some(b) => {
                let mut t = b.to_vec();
                add_into(&mut t, &streamed);
                t
            }
        }
    }
}

/// Component 0's options 0..`options` cut into chunks of [`CHUNK`]; the
/// partial sums of the chunks in `shard`'s range, run in parallel.
fn chunk_partials(
    d: &StepData<'_>,
    options: usize,
    shard: Shard,
    base: Option<Vec<[f64; 3]>>,
    part: impl Fn(std::ops::Range<usize>, &mut [[f64; 3]]) + Sync,
) -> StepParts {
    let total_chunks = options.div_ceil(CHUNK);
    let mine = shard.range(total_chunks);
    let chunks = mine
        .clone()
        .into_par_iter()
        .map(|c| {
            let mut acc = vec![[0.0; 3]; d.eps.len()];
            part(c * CHUNK..((c + 1) * CHUNK).min(options), &mut acc);
            acc
        })
        .collect();
    StepParts { base: if shard.index() == 0 { base } else { None }, first_chunk: mine.start, total_chunks, chunks }
}

/// Σ over tuples with at least one failure of p(τ)·[P(|r| > ε), P(|r| <= ε)],
/// per threshold: (TP, FN), as the parts `shard` computes.  Deterministic
/// whatever the thread count: the top-level options are cut into fixed
/// chunks whose partial sums are added in chunk order.
pub(crate) fn failed_parts(d: &StepData<'_>, shard: Shard) -> StepParts {
    let leaf = d.cutoff.map(|_| {
        let last = d.resp.len() - 1;
        SortedLeaf::new(&d.resp[last], d.pmf[last])
    });
    if let (Some(l), Some(cut)) = (&leaf, d.cutoff)
        && let Some(parts) = interpolated_parts(d, l, cut, shard)
    {
        return parts;
    }
    // With one component the bounded leaf is the whole sum; otherwise
    // component 0's options (healthy, or failed at τ = 1..=k) are split.
    let options = if d.resp.len() == 1 && leaf.is_some() { 1 } else { d.k + 1 };
    chunk_partials(d, options, shard, None, |r, acc| match (&leaf, d.cutoff) {
        (Some(l), Some(cut)) => walk(d, 0, r, Prefix::START, acc, &|_, pre: Prefix, acc: &mut [[f64; 3]]| {
            bounded_leaf(d, l, cut, pre.offset, pre.prob, pre.any_failed, acc)
        }),
        _ => walk(d, 0, r, Prefix::START, acc, &|options, pre: Prefix, acc: &mut [[f64; 3]]| {
            let last = d.resp.len() - 1;
            let mut failures = options;
            if failures.start == 0 {
                // The last component healthy: a failed tuple only if another has failed.
                let p = pre.prob * d.survival[last];
                if p > 0.0 && pre.any_failed {
                    add_term(acc, d.eps, d.base + pre.offset, d.sd, p);
                }
                failures.start = 1;
            }
            let taus = failures.start - 1..failures.end - 1;
            add_sums(acc, d, d.base + pre.offset, &d.resp[last][taus.clone()], &d.pmf[last][taus], pre.prob);
        }),
    })
}

/// The other components' contribution to a tuple: summed response, weight,
/// and whether one of them has failed.
#[derive(Clone, Copy)]
struct Prefix {
    offset: f64,
    prob: f64,
    any_failed: bool,
}

impl Prefix {
    const START: Prefix = Prefix { offset: 0.0, prob: 1.0, any_failed: false };
}

/// What a walk does with the last component's options (a range of them)
/// given the prefix of the others.
type Leaf<'l> = dyn Fn(std::ops::Range<usize>, Prefix, &mut [[f64; 3]]) + Sync + 'l;

/// Depth-first over the options of components i, i+1, … (option o: 0 =
/// healthy at k, o >= 1 = failed at τ = o), handing the last component's
/// options to `leaf`; zero-weight branches are pruned.
fn walk(
    d: &StepData<'_>,
    i: usize,
    options: std::ops::Range<usize>,
    pre: Prefix,
    acc: &mut [[f64; 3]],
    leaf: &Leaf<'_>,
) {
    if i + 1 == d.resp.len() {
        leaf(options, pre, acc);
        return;
    }
    for o in options {
        let (prob, shift, any_failed) = d.option(i, o, pre.prob, pre.any_failed);
        if prob > 0.0 {
            walk(d, i + 1, 0..d.k + 1, Prefix { offset: pre.offset + shift, prob, any_failed }, acc, leaf);
        }
    }
}

/// An upper bound on the Lebesgue constant Σ|l_i(t)| of four-point Lagrange
/// interpolation on equispaced nodes for t in [0, 3] (its maximum, in the
/// end intervals, is about 1.63): node errors reach an interpolated value
/// multiplied by at most this.
const LEBESGUE: f64 = 2.0;

/// sup over x of |(x³ - 3x) φ(x)| (about 0.5507, at x ≈ 0.742), rounded up:
/// bounds |∂⁴P/∂m⁴| by 2·this/σ⁴ for both P(|N(m, σ²)| > ε) and P(|N(m, σ²)| <= ε).
const MAX_HE3_PDF: f64 = 0.551;

/// Bounded mode with ℓ >= 2: the last component's sum S(o) = Σ_τ P(τ)·P(|r| ≷ ε
/// | mean = base + o + g(τ)) depends on the other components only through
/// their summed response o, so it is tabulated on a uniform grid of o and
/// interpolated linearly for every combination in which some other component
/// has failed; the combination where all others are healthy is summed
/// directly.  Four-point Lagrange interpolation errs by at most
/// h⁴/24·sup|S''''| with sup|S''''| <= W·2·MAX_HE3_PDF/σ⁴ (W the last
/// component's failure mass).  The budget, each part weighted by the mass it
/// applies to: the direct sum's cutoff tol/2; the interpolation tol/4; the
/// nodes' cutoff tol/8 of node error, which reaches an interpolated value
/// amplified by at most the Lebesgue constant 2 (so tol/4).  The charged
/// bounds therefore add to at most tol.  `None` when the grid would not be
/// smaller than the combinations it replaces.
fn interpolated_parts(d: &StepData<'_>, leaf: &SortedLeaf, cut: Cutoff, shard: Shard) -> Option<StepParts> {
    let l = d.resp.len();
    if l < 2 || d.k == 0 {
        return None;
    }
    let last = l - 1;
    let (mut o_min, mut o_max) = (0.0f64, 0.0f64);
    for r in &d.resp[..last] {
        o_min += r.iter().copied().fold(0.0, f64::min);
        o_max += r.iter().copied().fold(0.0, f64::max);
    }
    let w_leaf: f64 = leaf.prefix[leaf.g.len()];
    let w_outer_failed = -d.survival[..last].iter().map(|s| s.ln()).sum::<f64>().exp_m1();
    // Budget: the direct sum's cutoff has tol/2 (cutoff_for); the nodes'
    // cutoff tol/8 over the tabulated mass, charged twice (LEBESGUE) in
    // `Interpolation::add`; the interpolation tol/4.
    let tabulated_mass = w_outer_failed * w_leaf;
    let node_cut = cutoff_for(0.5 * cut.tol / LEBESGUE, tabulated_mass);
    let fourth = w_leaf * 2.0 * MAX_HE3_PDF / d.sd.powi(4);
    let budget = 0.25 * cut.tol;
    // Four-point Lagrange on equispaced nodes: |error| <= max|Π(t - i)|/24 · h⁴ · sup|S''''|,
    // with max over t in [0, 3] of |t(t-1)(t-2)(t-3)| = 1 (in the end intervals; 9/16 in the middle).
    let lagrange = 1.0 / 24.0;
    let h = if w_outer_failed * fourth > 0.0 {
        (budget / (w_outer_failed * lagrange * fourth)).powf(0.25)
    } else {
        f64::INFINITY
    };
    let span = o_max - o_min;
    // Counted in f64 first: span/h can exceed usize (tiny tol or σ, huge responses).
    let nodes = if span > 0.0 { (span / h).ceil().max(3.0) + 1.0 } else { 4.0 };
    let combos = (d.k as f64).powi(last as i32);
    if nodes.is_nan() || nodes > 0.25 * combos {
        return None;
    }
    let nodes = nodes as usize;
    let step = span / (nodes - 1) as f64;
    let unit_bound = lagrange * step.powi(4) * fourth;
    // The table: S at every node, per threshold, [TP, FN, cutoff bound].
    let table: Vec<Vec<[f64; 3]>> = (0..nodes)
        .into_par_iter()
        .with_min_len(16)
        .map(|j| {
            let mut acc = vec![[0.0; 3]; d.eps.len()];
            bounded_leaf(d, leaf, node_cut, o_min + step * j as f64, 1.0, false, &mut acc);
            acc
        })
        .collect();
    // All other components healthy: summed directly (the leaf's own healthy option is H0, excluded).
    let mut base = vec![[0.0; 3]; d.eps.len()];
    let healthy: f64 = d.survival[..last].iter().product();
    bounded_leaf(d, leaf, cut, 0.0, healthy, false, &mut base);
    // Every combination with some other component failed, streamed.
    let interp = Interpolation { d, table: &table, o_min, step, unit_bound };
    Some(chunk_partials(d, d.k + 1, shard, Some(base), |r, acc| {
        walk(d, 0, r, Prefix::START, acc, &|_, pre: Prefix, acc: &mut [[f64; 3]]| {
            if pre.any_failed {
                interp.add(pre.offset, pre.prob, acc);
            }
        })
    }))
}

/// The table of [`interpolated_parts`] and how to read it.
struct Interpolation<'a> {
    d: &'a StepData<'a>,
    table: &'a [Vec<[f64; 3]>],
    o_min: f64,
    step: f64,
    unit_bound: f64,
}

impl Interpolation<'_> {
    /// Weight w times S(o) interpolated (four-point Lagrange), plus the leaf's
    /// healthy option exactly.  The nodes' own cutoff errors pass through the
    /// interpolation amplified by at most its Lebesgue constant (< 2 here).
    fn add(&self, o: f64, w: f64, acc: &mut [[f64; 3]]) {
        let d = self.d;
        let n = self.table.len();
        let x = if self.step > 0.0 { ((o - self.o_min) / self.step).clamp(0.0, (n - 1) as f64) } else { 0.0 };
        let j = (x.floor() as usize).clamp(1, n - 3) - 1; // nodes j..j+3
        let t = x - j as f64; // in [0, 3]
        let l = [
            -(t - 1.0) * (t - 2.0) * (t - 3.0) / 6.0,
            t * (t - 2.0) * (t - 3.0) / 2.0,
            -t * (t - 1.0) * (t - 3.0) / 2.0,
            t * (t - 1.0) * (t - 2.0) / 6.0,
        ];
        let healthy = w * d.survival[d.resp.len() - 1];
        for (e_idx, (a, &e)) in acc.iter_mut().zip(d.eps).enumerate() {
            let (mut tp, mut fn_, mut node_err) = (0.0, 0.0, 0.0f64);
            for (li, row) in l.iter().zip(&self.table[j..j + 4]) {
                tp += li * row[e_idx][0];
                fn_ += li * row[e_idx][1];
                node_err = node_err.max(row[e_idx][2]);
            }
            a[0] += w * tp.max(0.0);
            a[1] += w * fn_.max(0.0);
            a[2] += w * (LEBESGUE * node_err + self.unit_bound);
            if healthy > 0.0 {
                let m = d.base + o;
                let out = prob_outside(e, m, d.sd);
                a[0] += healthy * out;
                a[1] += healthy * if out <= 0.5 { 1.0 - out } else { prob_inside(e, m, d.sd) };
            }
        }
    }
}

/// The last component's options for a fixed outer offset and weight, in
/// bounded mode: the healthy option exactly, failures at τ = 1..=k through
/// the sorted leaf — far-inside terms count (0, 1), far-outside (1, 0), the
/// rest are evaluated; every skipped unit of weight adds 2Q(c) to the bound.
#[allow(clippy::too_many_arguments)]
fn bounded_leaf(
    d: &StepData<'_>,
    leaf: &SortedLeaf,
    cut: Cutoff,
    offset: f64,
    prob: f64,
    any_failed: bool,
    acc: &mut [[f64; 3]],
) {
    let last = d.resp.len() - 1;
    if any_failed {
        let p = prob * d.survival[last];
        if p > 0.0 {
            add_term(acc, d.eps, d.base + offset, d.sd, p);
        }
    }
    let shift = d.base + offset;
    let band = cut.sigmas * d.sd;
    for (a, &e) in acc.iter_mut().zip(d.eps) {
        // Mean m = shift + g.  Far outside: |m| > e + band; far inside: |m| < e - band.
        let i_lo_out = leaf.index(-(e + band) - shift);
        let i_hi_out = leaf.index((e + band) - shift);
        let (i_in_lo, i_in_hi) = if e > band {
            (leaf.index(-(e - band) - shift), leaf.index((e - band) - shift))
        } else {
            (i_lo_out, i_lo_out)
        };
        let (i_in_lo, i_in_hi) = (i_in_lo.max(i_lo_out), i_in_hi.max(i_in_lo).min(i_hi_out));
        let w_out = leaf.weight(0, i_lo_out) + leaf.weight(i_hi_out, leaf.g.len());
        let w_in = leaf.weight(i_in_lo, i_in_hi);
        a[0] += prob * w_out;
        a[1] += prob * w_in;
        a[2] += prob * (w_out + w_in) * cut.per_weight;
        for r in [i_lo_out..i_in_lo, i_in_hi..i_hi_out] {
            let sums = threshold_sums(e, shift, &leaf.g[r.clone()], &leaf.w[r], prob, d.sd)
                .expect("the sorted leaf's responses and weights have one length");
            a[0] += sums.outside;
            a[1] += sums.inside;
        }
    }
}

/// Adds, for every threshold, the (TP, FN) sums of the terms with means
/// `shift + g[j]` and weights `scale·w[j]` (one component's failure times).
fn add_sums(acc: &mut [[f64; 3]], d: &StepData<'_>, shift: f64, g: &[f64], w: &[f64], scale: f64) {
    for (a, &e) in acc.iter_mut().zip(d.eps) {
        let sums = threshold_sums(e, shift, g, w, scale, d.sd).expect("responses and pmf have one length");
        a[0] += sums.outside;
        a[1] += sums.inside;
    }
}

/// Adds one Gaussian term of weight w and mean m to every threshold's (TP, FN).
#[inline]
fn add_term(acc: &mut [[f64; 3]], eps: &[f64], m: f64, sd: f64, w: f64) {
    for (a, &e) in acc.iter_mut().zip(eps) {
        let out = prob_outside(e, m, sd);
        // The small side directly: 1 - out only where it is at least 1/2.
        let inside = if out <= 0.5 { 1.0 - out } else { prob_inside(e, m, sd) };
        a[0] += w * out;
        a[1] += w * inside;
    }
}

/// Metrics at one step from the failed-tuple sums and the fault-free term:
/// thresholds `eps`, fault-free mean `base` and deviation `sd`, `healthy` =
/// P(no component failed by k).
pub(crate) fn step_metrics(
    eps: &[f64],
    base: f64,
    sd: f64,
    healthy: f64,
    failed: &[[f64; 3]],
    p_h1: f64,
) -> Vec<StepMetrics> {
    eps.iter()
        .zip(failed)
        .map(|(&e, &[tp, fn_, error_bound])| {
            let p_f = prob_outside(e, base, sd);
            StepMetrics {
                p_tn: healthy * prob_inside(e, base, sd),
                p_fp: healthy * p_f,
                p_fn: fn_,
                p_tp: tp,
                p_d: if p_h1 > 0.0 { Some((tp / p_h1).min(1.0)) } else { None },
                p_f,
                error_bound,
                healthy_error_bound: 0.0,
            }
        })
        .collect()
}

/// P(H_1,k) = 1 - Π P(τ_i > k), formed as -expm1(Σ ln1p(-P(τ_i <= k))).
pub(crate) fn p_h1(comps: &[FaultComponent], k: usize) -> f64 {
    -comps.iter().map(|c| (-c.law.failed_by(k)).ln_1p()).sum::<f64>().exp_m1()
}

/// Seed 000's metrics at the steps `at` (all of 0..=horizon when empty) for
/// every threshold, by the chosen algorithm of Table I, exact or bounded.
///
/// # Errors
/// Bad shapes or thresholds ([`Detector::check`]), at least one component
/// needed, a step beyond the horizon, shifting an LTV system, a general-chain
/// enumeration of a non-geometric law or of more than 4^13 sequences.
///
/// # Accuracy
/// Each term is a normal interval probability with relative error below 1e-13
/// (fdcert-gauss); sums of positive terms keep that, so every metric has a
/// relative error below 1e-12 plus the rounding of the conditional means
/// (tests: the four algorithms agree to 1e-13 on small horizons).
///
/// [ref: seed000 eqs. (3)-(8); seed000 Table I]
pub fn analyze<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    at: &[usize],
    options: &AnalysisOptions<'_>,
) -> Result<Analysis, FaultChainError> {
    let plan = Plan::new(det, comps, thresholds, at, options)?;
    let out = match plan.algorithm {
        Algorithm::GeneralChain => oracle::general_chain(det, comps, thresholds, &plan.steps, &plan.nom)?,
        Algorithm::Restricted => oracle::restricted(det, comps, thresholds, &plan.steps, &plan.nom)?,
        _ => {
            let mut out = Vec::with_capacity(plan.steps.len());
            fast(det, comps, thresholds, &plan, options, Shard::WHOLE, |s, parts| {
                let failed =
                    StepParts::total(parts.base.as_deref(), parts.chunks.iter().map(Vec::as_slice), s.eps.len());
                out.push(step_metrics(&s.eps, s.base, s.sd, s.healthy, &failed, s.p_h1));
            })?;
            out
        }
    };
    Ok(plan.analysis(comps, thresholds, out))
}

/// What an analysis does, checked and decided before any sum: the steps,
/// the algorithm that runs, the fault-free moments.
/// The steps to report: `at`, or every step 0..=horizon when empty.
///
/// # Errors
/// A step beyond the horizon, or steps not strictly increasing.
pub(crate) fn reported_steps(horizon: usize, at: &[usize]) -> Result<Vec<usize>, FaultChainError> {
    let steps: Vec<usize> = if at.is_empty() { (0..=horizon).collect() } else { at.to_vec() };
    if let Some(&bad) = steps.iter().find(|&&k| k > horizon) {
        return Err(FaultChainError::InvalidParameter {
            name: "step",
            value: bad as f64,
            expected: "within the horizon of the known input",
        });
    }
    if let Some(w) = steps.windows(2).find(|w| w[1] <= w[0]) {
        return Err(FaultChainError::InvalidParameter {
            name: "step",
            value: w[1] as f64,
            expected: "after the step before it (the steps must be strictly increasing)",
        });
    }
    Ok(steps)
}

pub(crate) struct Plan {
    pub steps: Vec<usize>,
    pub algorithm: Algorithm,
    pub nom: Nominal,
}

impl Plan {
    pub(crate) fn new<D: Dynamics>(
        det: &Detector<'_, D>,
        comps: &[FaultComponent],
        thresholds: &[Threshold],
        at: &[usize],
        options: &AnalysisOptions<'_>,
    ) -> Result<Plan, FaultChainError> {
        det.check(comps, thresholds)?;
        require_permanent(comps)?;
        if let Precision::Bounded { tol } = options.precision
            && !(MIN_TOLERANCE..1.0).contains(&tol)
        {
            return Err(FaultChainError::InvalidParameter {
                name: "tolerance",
                value: tol,
                expected: "in [1e-12, 1) (every metric's own evaluation errs by up to 1e-12 of its value)",
            });
        }
        if comps.is_empty() {
            return Err(FaultChainError::Dimension { what: "fault components", expected: 1, found: 0 });
        }
        let steps = reported_steps(det.horizon(), at)?;
        let last = *steps.last().expect("non-empty");
        let lti = is_time_invariant(det.system, last)?;
        let algorithm = match options.algorithm {
            Algorithm::Auto if lti => Algorithm::Shift,
            Algorithm::Auto => Algorithm::Superposition,
            Algorithm::Shift if !lti => {
                return Err(FaultChainError::Unsupported(
                    "shifting needs an LTI system; this one varies with k (use superposition)".into(),
                ));
            }
            a => a,
        };
        Ok(Plan { nom: nominal(det, last)?, steps, algorithm })
    }

    /// The analysis from the metrics of every step (per step, per threshold).
    pub(crate) fn analysis(
        &self,
        comps: &[FaultComponent],
        thresholds: &[Threshold],
        out: Vec<Vec<StepMetrics>>,
    ) -> Analysis {
        Analysis {
            mean: self.steps.iter().map(|&k| self.nom.mean[k]).collect(),
            std: self.steps.iter().map(|&k| self.nom.sd[k]).collect(),
            p_h1: self.steps.iter().map(|&k| p_h1(comps, k)).collect(),
            k: self.steps.clone(),
            thresholds: series(thresholds, &out),
            algorithm: self.algorithm,
        }
    }
}

/// Per-threshold series from metrics given per step, per threshold.
pub(crate) fn series(thresholds: &[Threshold], out: &[Vec<StepMetrics>]) -> Vec<ThresholdSeries> {
    thresholds
        .iter()
        .enumerate()
        .map(|(j, t)| ThresholdSeries { threshold: t.clone(), steps: out.iter().map(|s| s[j]).collect() })
        .collect()
}

/// The fault-free side of one step, the same in every shard.
pub(crate) struct StepFree {
    pub eps: Vec<f64>,
    pub base: f64,
    pub sd: f64,
    /// P(no component failed by k).
    pub healthy: f64,
    pub p_h1: f64,
}

/// Superposition or shifting: the responses are maintained, the sums
/// streamed; `emit` receives each wanted step's fault-free side and the
/// parts of its failed-tuple sums that `shard` computes.
pub(crate) fn fast<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    plan: &Plan,
    options: &AnalysisOptions<'_>,
    shard: Shard,
    mut emit: impl FnMut(StepFree, StepParts),
) -> Result<(), FaultChainError> {
    let steps = &plan.steps;
    let last = *steps.last().expect("non-empty");
    let mut responses = match plan.algorithm {
        Algorithm::Shift => Responses::shift(det, comps, last)?,
        _ => Responses::superposition(comps),
    };
    let pmf: Vec<Vec<f64>> = comps.iter().map(|c| (1..=last).map(|j| c.law.at(j)).collect()).collect();
    let mut resp = vec![Vec::new(); comps.len()];
    let mut done = 0;
    let mut wanted = steps.iter().peekable();
    let shift = plan.algorithm == Algorithm::Shift;
    for k in 0..=last {
        let needed = wanted.peek() == Some(&&k);
        if !needed && shift {
            continue;
        }
        responses.at(det, comps, k, &mut resp)?;
        if !needed {
            continue;
        }
        if let Some(&g) = resp.iter().flatten().find(|g| !g.is_finite()) {
            return Err(FaultChainError::InvalidParameter {
                name: "fault response",
                value: g,
                expected: "finite (the fault signal drives the residual beyond the floating-point range)",
            });
        }
        wanted.next();
        let eps: Vec<f64> = thresholds.iter().map(|t| t.at(k)).collect();
        let survival: Vec<f64> = comps.iter().map(|c| c.law.survival(k)).collect();
        let pmf_k: Vec<&[f64]> = pmf.iter().map(|p| &p[..k]).collect();
        let ph1 = p_h1(comps, k);
        let cutoff = match options.precision {
            Precision::Exact => None,
            Precision::Bounded { tol } => Some(cutoff_for(tol, ph1)),
        };
        let d = StepData {
            k,
            base: plan.nom.mean[k],
            sd: plan.nom.sd[k],
            eps: &eps,
            resp: &resp,
            pmf: &pmf_k,
            survival: &survival,
            cutoff,
        };
        let parts = failed_parts(&d, shard);
        let free = StepFree { base: d.base, sd: d.sd, healthy: survival.iter().product(), p_h1: ph1, eps };
        emit(free, parts);
        done += 1;
        if let Some(cb) = options.progress {
            cb(done, steps.len());
        }
    }
    Ok(())
}

/// The conditional Gaussian mixture of seed 000 eq. (9) at step k: `visit`
/// is called once per failure-time tuple with non-zero probability, with
/// P(θ_{0:k}), the conditional mean r̂_k and the failure times (`None` =
/// healthy at k); every component has the same standard deviation
/// sqrt(Q_k), which is returned.  The tuples are streamed, never stored.
///
/// # Errors
/// As [`analyze`], and a step beyond the horizon.
///
/// [ref: seed000 eq. (9)]
pub fn mixture<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    k: usize,
    mut visit: impl FnMut(f64, f64, &[Option<usize>]),
) -> Result<f64, FaultChainError> {
    det.check(comps, &[Threshold::Constant(1.0)])?;
    require_permanent(comps)?;
    if k > det.horizon() {
        return Err(FaultChainError::InvalidParameter {
            name: "step",
            value: k as f64,
            expected: "within the horizon of the known input",
        });
    }
    let nom = nominal(det, k)?;
    let mut responses = if is_time_invariant(det.system, k)? {
        Responses::shift(det, comps, k)?
    } else {
        Responses::superposition(comps)
    };
    let mut resp = vec![Vec::new(); comps.len()];
    let first = if matches!(responses, Responses::Shift { .. }) { k } else { 0 };
    for j in first..=k {
        responses.at(det, comps, j, &mut resp)?;
    }
    let walk = MixtureWalk { comps, resp: &resp, k };
    walk.visit(0, nom.mean[k], 1.0, &mut vec![None; comps.len()], &mut visit);
    Ok(nom.sd[k])
}

/// What [`mixture`] calls per tuple: weight, conditional mean, failure times.
type Visitor<'v> = dyn FnMut(f64, f64, &[Option<usize>]) + 'v;

/// The depth-first walk of [`mixture`] over the components' options at step k.
struct MixtureWalk<'a> {
    comps: &'a [FaultComponent],
    resp: &'a [Vec<f64>],
    k: usize,
}

impl MixtureWalk<'_> {
    fn visit(&self, i: usize, mean: f64, prob: f64, tuple: &mut [Option<usize>], visit: &mut Visitor<'_>) {
        if i == self.comps.len() {
            visit(prob, mean, tuple);
            return;
        }
        let healthy = prob * self.comps[i].law.survival(self.k);
        if healthy > 0.0 {
            tuple[i] = None;
            self.visit(i + 1, mean, healthy, tuple, visit);
        }
        for tau in 1..=self.k {
            let p = prob * self.comps[i].law.at(tau);
            if p > 0.0 {
                tuple[i] = Some(tau);
                self.visit(i + 1, mean + self.resp[i][tau - 1], p, tuple, visit);
            }
        }
        tuple[i] = None;
    }
}
