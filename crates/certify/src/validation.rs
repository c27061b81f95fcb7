//! Rare-event validation of a certification: statistical estimates of the
//! false alarm, the missed detection and P_S,N by importance sampling, with
//! confidence intervals and the estimators' diagnostics, from a seed (Hu &
//! Seiler 2015 Sec. 4.2 names importance sampling for time-correlated
//! residuals; plain Monte Carlo cannot see 1e-7 in a minute).
//!
//! # Estimators (docs/certify.md, "validation")
//! Both work on windows of the stationary Gaussian noise process, sampled from
//! its Toeplitz covariance; L is the lag beyond which |β_l| <= 1e-8 β_0.
//! - **False alarm** P(∪_j A_j), A_j = {|r_j| > H}, j = 1..N: the union
//!   estimator of Adler, Blanchet & Liu (2008): draw J uniformly in 1..N, draw
//!   r_J from the stationary law conditioned on A_J (a truncated normal), the
//!   frames J-L … J+L from their law given r_J, and count the alarms C >= 1
//!   among them; N·P(A_1)/C is unbiased for the union when C counts every
//!   frame, and counting only the window drops alarms more than L frames away,
//!   which raises the estimate by at most about Np1·E[alarms outside | A_J] ≈
//!   (N p1)², p1 = P(A_1) (the correlation beyond L being below 1e-8): the
//!   interval's lower end is lowered by that allowance, negligible for rare
//!   alarms and large when N p1 is not small.  Its relative error stays
//!   bounded as H grows.  Where no sample sees a second alarm (every weight
//!   N p1, zero sample variance: a high threshold), the normal interval
//!   would be a point; the lower end is then N p1 · 0.025^(1/n), from the
//!   Clopper–Pearson bound on P(C >= 2) with none seen.
//! - **Missed detection** Σ_k M(k) P[T1=k] = q̂1 E[M(K)], K drawn from the
//!   primary's failure law given T1 <= N: the frames K-L … K+N0-1 by
//!   sequential conditional sampling (the Geweke–Hajivassiliou–Keane
//!   estimator): with the window's Cholesky factor, each frame's standard
//!   normal, tilted to the dominating point of the miss event (the point of
//!   the stay box nearest the origin in the metric Σ⁻¹, see
//!   [`crate::halfspace_miss_bound`], as in Botev's minimax tilting), is drawn
//!   truncated to where the frame stays inside its band given the frames
//!   before; the weight is the product of those conditional probabilities
//!   and the tilt's likelihood ratio.  The tilt (none, which is exact for
//!   independent frames; half; or the full dominating point) is the one with
//!   the smallest coefficient of variation on a pilot batch of its own stream.  Ignoring the healthy frames before K-L raises
//!   M(K) by about P(alarm there) M(K) <= N p1 M(K) (asymptotic
//!   independence), the allowance taken off the interval's lower end.
//!   M(1) (the largest M(k)) is estimated the same way with K = 1.
//! - **P_S,N**: eq. (16) with the two estimates; the hardware terms are exact.
//!
//! Samples are drawn in batches of [`BATCH`] from ChaCha20 streams numbered
//! by estimator and batch, so the result is the same bit for bit whatever the
//! thread count.  Intervals are 95 % normal intervals (z = 1.96).

use crate::error::CertifyError;
use crate::miss_bound::{cholesky, cholesky_solve, halfspace_miss_bound, toeplitz};
use crate::problem::Problem;
use fdcert_gauss::prob_outside;
use fdcert_reliability::FailureTime;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, Exp1, StandardNormal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Samples per batch (and per random stream).
pub const BATCH: u64 = 1000;
/// The largest correlation window L accepted (the window covariance is dense).
pub const MAX_WINDOW: usize = 1000;
/// |β_l| <= this fraction of β_0 beyond the window.
const WINDOW_CORRELATION: f64 = 1e-8;
/// The 97.5 % standard normal quantile.
const Z: f64 = 1.959_963_984_540_054;
/// Batches per round of the relative-error stopping rule.
const ROUND: u64 = 8;
/// The documented relative accuracy of each normal interval probability a
/// weight is built from (fdcert-gauss: `prob_inside`, `prob_outside`, `norm_sf`).
const INTERVAL_ACCURACY: f64 = 1e-13;

/// Widens an estimate's interval by the numerical error of its weights: each is
/// a product of `factors` interval probabilities of relative error at most
/// [`INTERVAL_ACCURACY`], so the mean may be off by `factors` times that
/// relative beside its statistical error.  (A zero-variance estimator —
/// independent frames — otherwise reports a one-point interval that rounding
/// alone misses.)
fn widen_by_numerical_error(e: &mut Estimate, factors: usize) {
    let err = e.value * factors as f64 * INTERVAL_ACCURACY;
    e.ci_low = (e.ci_low - err).max(0.0);
    e.ci_high += err;
}

/// How to validate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ValidationOptions {
    /// Most samples per estimator (rounded up to whole batches).
    pub samples: u64,
    /// The seed of every stream.
    pub seed: u64,
    /// Stop an estimator once its interval's half-width is at most this
    /// fraction of its value (checked after every round of 8 batches).
    pub rel_target: Option<f64>,
}

/// One importance-sampling estimate with its diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Estimate {
    /// The estimate (the mean weight).
    pub value: f64,
    /// The 95 % interval.
    pub ci_low: f64,
    /// The 95 % interval.
    pub ci_high: f64,
    /// Samples used.
    pub samples: u64,
    /// Coefficient of variation of the weights, sd/mean.
    pub cv: f64,
    /// Effective sample size (Σw)²/Σw².
    pub ess: f64,
    /// The largest weight's share of the sum.
    pub max_weight_share: f64,
    /// How much the window's truncation can raise the estimate (see the
    /// module doc); `ci_low` is lowered by it.
    pub bias_allowance: f64,
    /// The value and interval as the estimator gave them, when they left
    /// [0, 1] and `value`, `ci_low`, `ci_high` were clamped to it (`None`
    /// when nothing moved).  The weights can exceed 1: the false alarm's
    /// N p1 / C counts only the alarms inside the window (large when N p1 is
    /// not small), and the widening by the numerical error raises an upper
    /// end at 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unclamped: Option<Unclamped>,
}

/// An estimate's numbers before they were clamped to [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Unclamped {
    /// The estimate.
    pub value: f64,
    /// The interval's lower end.
    pub ci_low: f64,
    /// The interval's upper end.
    pub ci_high: f64,
}

impl Estimate {
    /// The estimate of a probability, clamped to [0, 1], the estimator's own
    /// numbers kept in `unclamped` when any of them was outside.
    fn as_probability(self) -> Estimate {
        let clamp = |p: f64| p.clamp(0.0, 1.0);
        let (value, ci_low, ci_high) = (clamp(self.value), clamp(self.ci_low), clamp(self.ci_high));
        if (value, ci_low, ci_high) == (self.value, self.ci_low, self.ci_high) {
            return self;
        }
        let unclamped = Some(Unclamped { value: self.value, ci_low: self.ci_low, ci_high: self.ci_high });
        Estimate { value, ci_low, ci_high, unclamped, ..self }
    }

    /// Whether the estimator's value itself was outside [0, 1] (it was
    /// clamped): no probability, so it cannot agree with any computed one.
    ///
    /// [ref: beyond]
    pub fn impossible(&self) -> bool {
        self.unclamped.is_some_and(|u| !(0.0..=1.0).contains(&u.value))
    }
}

/// The estimates of a validation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Validation {
    /// The N-step false alarm probability.
    pub false_alarm: Estimate,
    /// M(1), the largest missed-detection probability.
    pub missed_detection: Estimate,
    /// E[M(K)] for K from the primary's failure law within the window.
    pub missed_average: Estimate,
    /// P_S,N over the window.
    pub p_system: Estimate,
    /// The correlation window L, frames.
    pub window: usize,
    /// The seed.
    pub seed: u64,
}

/// Running sums of the weights of one batch (or of several, merged in batch
/// order); what a shard of a validation records per batch.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BatchSums {
    n: u64,
    sum: f64,
    sum_sq: f64,
    max: f64,
}

impl BatchSums {
    fn add(&mut self, w: f64) {
        self.n += 1;
        self.sum += w;
        self.sum_sq += w * w;
        self.max = self.max.max(w);
    }

    fn merge(self, o: BatchSums) -> BatchSums {
        BatchSums { n: self.n + o.n, sum: self.sum + o.sum, sum_sq: self.sum_sq + o.sum_sq, max: self.max.max(o.max) }
    }

    fn estimate(&self) -> Estimate {
        let n = self.n as f64;
        let mean = self.sum / n;
        let var = ((self.sum_sq / n - mean * mean) * n / (n - 1.0)).max(0.0);
        let half = Z * (var / n).sqrt();
        Estimate {
            value: mean,
            ci_low: (mean - half).max(0.0),
            ci_high: mean + half,
            samples: self.n,
            cv: if mean > 0.0 { var.sqrt() / mean } else { f64::NAN },
            ess: if self.sum_sq > 0.0 { self.sum * self.sum / self.sum_sq } else { 0.0 },
            max_weight_share: if self.sum > 0.0 { self.max / self.sum } else { 0.0 },
            bias_allowance: 0.0,
            unclamped: None,
        }
    }
}

/// One estimator's batches in a shard: its part of the `total` batches,
/// from `first`, each batch's sums.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatchRun {
    total: u64,
    first: u64,
    sums: Vec<BatchSums>,
}

/// Which batches the estimators draw.
enum Draws<'a> {
    /// All of them (stopping early at the relative target).
    All,
    /// Shard `index` of `count`: a contiguous part of every estimator's batches.
    Shard { index: u64, count: u64 },
    /// None: every batch's sums given, per estimator (a merge).
    Replay(&'a [Vec<BatchSums>; 3]),
}

/// A callback told (batches done, batches in all) as a validation samples.
pub type BatchProgress<'p> = Option<&'p (dyn Fn(u64, u64) + Sync)>;

/// How the estimators sample: the options, which batches they draw, and
/// whom to tell how far they are.
struct Sampling<'a> {
    options: &'a ValidationOptions,
    draws: &'a Draws<'a>,
    progress: BatchProgress<'a>,
    /// How many estimators share the progress count.
    estimators: u64,
    done: std::sync::atomic::AtomicU64,
}

impl Sampling<'_> {
    /// One batch done, of all the estimators' batches.
    fn tick(&self, batches: u64) {
        if let Some(report) = self.progress {
            let done = self.done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            report(done, self.estimators * batches);
        }
    }
}

/// Runs batches of one estimator (numbered 1, 2, 3) as `s.draws` says; the
/// estimate from the sums of the batches run, added in batch order, and those sums.
fn run(s: &Sampling<'_>, estimator: u64, sample: &(impl Fn(&mut ChaCha20Rng) -> f64 + Sync)) -> (Estimate, BatchRun) {
    let (options, draws) = (s.options, s.draws);
    let batches = options.samples.div_ceil(BATCH).max(2);
    let batch = |b: u64| {
        let mut rng = ChaCha20Rng::seed_from_u64(options.seed);
        rng.set_stream((estimator << 40) | b);
        let mut sums = BatchSums::default();
        for _ in 0..BATCH {
            sums.add(sample(&mut rng));
        }
        s.tick(batches);
        sums
    };
    let (first, sums): (u64, Vec<BatchSums>) = match draws {
        Draws::All => {
            let mut sums = Vec::new();
            let mut total = BatchSums::default();
            let mut next = 0;
            while next < batches {
                let end = (next + ROUND).min(batches);
                let round: Vec<BatchSums> = (next..end).into_par_iter().map(batch).collect();
                total = round.iter().copied().fold(total, BatchSums::merge);
                sums.extend(round);
                next = end;
                if let Some(rel) = options.rel_target {
                    let e = total.estimate();
                    if e.value > 0.0 && (e.ci_high - e.value) <= rel * e.value {
                        break;
                    }
                }
            }
            (0, sums)
        }
        &Draws::Shard { index, count } => {
            let at = |i: u64| (i as u128 * batches as u128 / count as u128) as u64;
            (at(index), (at(index)..at(index + 1)).into_par_iter().map(batch).collect())
        }
        Draws::Replay(given) => (0, given[estimator as usize - 1].clone()),
    };
    let total = sums.iter().copied().fold(BatchSums::default(), BatchSums::merge);
    (total.estimate(), BatchRun { total: batches, first, sums })
}

/// L y for the lower-triangular L.
fn lower_times(l: &[Vec<f64>], u: &[f64]) -> Vec<f64> {
    l.iter().enumerate().map(|(i, row)| (0..=i).map(|k| row[k] * u[k]).sum()).collect()
}

/// The window L of the nominal residual, and its autocovariances.
fn correlation_window(problem: &Problem) -> Result<(usize, Vec<f64>), CertifyError> {
    let r = problem.model().at(&problem.model().nominal_delta())?;
    let max = MAX_WINDOW + problem.timing().n0 as usize + 1;
    let beta = r.autocovariances(max)?;
    Ok((window_of(&beta)?, beta))
}

/// The correlation window L of [`estimate_false_alarm`]: the last lag with
/// |β_l| > 1e-8 β_0 (checked up to [`MAX_WINDOW`] + 1 or the last lag given).
///
/// # Errors
/// A correlation longer than [`MAX_WINDOW`] or than the lags given.
///
/// [ref: beyond]
pub fn window_of(beta: &[f64]) -> Result<usize, CertifyError> {
    let cut = WINDOW_CORRELATION * beta[0];
    let top = (MAX_WINDOW + 1).min(beta.len() - 1);
    let last = (0..=top).rev().find(|&l| beta[l].abs() > cut).unwrap_or(0);
    if last > MAX_WINDOW {
        return Err(CertifyError::Validation(format!(
            "the residual's correlation lasts more than {MAX_WINDOW} frames (|β_l/β_0| > 1e-8 at lag {last}); \
             the window estimators would need dense covariances of that size"
        )));
    }
    if last == top && top > 0 && top <= MAX_WINDOW {
        return Err(CertifyError::Validation(format!(
            "the residual's correlation has not decayed by the last lag given ({top}: |β_l/β_0| > 1e-8); give more lags"
        )));
    }
    Ok(last)
}

fn standard_normals(rng: &mut ChaCha20Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| StandardNormal.sample(rng)).collect()
}

/// The false alarm estimator (see the module doc) over `n` frames.
fn false_alarm(
    n: u64,
    beta: &[f64],
    window: usize,
    threshold: f64,
    s: &Sampling<'_>,
) -> Result<(Estimate, BatchRun), CertifyError> {
    let sd = beta[0].sqrt();
    let t = threshold / sd;
    let p1 = prob_outside(threshold, 0.0, sd);
    let d = 2 * window + 1;
    // The others given r_J (J at index `window`): mean (β_|i-J|/β0) r_J, covariance Σ_oo - Σ_oJ Σ_Jo / β0.
    let others: Vec<usize> = (0..d).filter(|&i| i != window).collect();
    let cov: Vec<Vec<f64>> = others
        .iter()
        .map(|&i| {
            others
                .iter()
                .map(|&j| beta[i.abs_diff(j)] - beta[i.abs_diff(window)] * beta[j.abs_diff(window)] / beta[0])
                .collect()
        })
        .collect();
    let l = if others.is_empty() {
        Vec::new()
    } else {
        cholesky(&cov)
            .ok_or_else(|| CertifyError::Validation("the window covariance given an alarm is singular".into()))?
    };
    let gain: Vec<f64> = others.iter().map(|&i| beta[i.abs_diff(window)] / beta[0]).collect();
    let sample = |rng: &mut ChaCha20Rng| -> f64 {
        let j = rng.random_range(1..=n) as i64;
        let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
        let r_j = sign * sd * truncated_normal(rng, t, f64::INFINITY);
        let noise = lower_times(&l, &standard_normals(rng, others.len()));
        let mut count = 1u32;
        for (idx, &i) in others.iter().enumerate() {
            let frame = j + i as i64 - window as i64;
            if frame >= 1 && frame <= n as i64 && (gain[idx] * r_j + noise[idx]).abs() > threshold {
                count += 1;
            }
        }
        n as f64 * p1 / f64::from(count)
    };
    let (mut e, batches) = run(s, 1, &sample);
    widen_by_numerical_error(&mut e, 1); // the weight N p1 / C
    // No sample saw a second alarm (every weight N p1): the sample variance is 0, but a cluster
    // rarer than 1/samples may exist.  P(C >= 2) <= 1 - 0.025^(1/n) at 97.5 % (Clopper–Pearson with
    // none seen), and E[N p1 / C] >= N p1 (1 - P(C >= 2)), so the lower end is at most N p1 · 0.025^(1/n).
    // (A weight N p1 / 2 among n lowers the mean by N p1 / 2n; rounding of the mean is far below N p1 / 4n.)
    if e.value >= n as f64 * p1 * (1.0 - 0.25 / e.samples as f64) {
        e.ci_low = e.ci_low.min(e.value * 0.025f64.powf(1.0 / e.samples as f64));
    }
    // Alarms beyond the window are missed in C: E[C - C_W | A_J] <= about (N - |W|) p1.
    e.bias_allowance = (n as f64 * p1).powi(2).min(e.value);
    e.ci_low = (e.ci_low - e.bias_allowance).max(0.0);
    Ok((e, batches))
}

/// P(a <= Z <= b) for a standard normal, tail-accurate (infinite ends allowed).
fn standard_interval(a: f64, b: f64) -> f64 {
    match (a.is_finite(), b.is_finite()) {
        (false, false) => 1.0,
        (true, false) => fdcert_gauss::norm_sf(a),
        (false, true) => fdcert_gauss::norm_sf(-b),
        (true, true) => fdcert_gauss::prob_inside(0.5 * (b - a), 0.5 * (a + b), 1.0),
    }
}

/// Z conditioned on a <= Z <= b (a < b): rejection from the normal in the body, from a
/// translated exponential in a tail (Robert 1995), from a uniform on a narrow interval.
fn truncated_normal(rng: &mut ChaCha20Rng, a: f64, b: f64) -> f64 {
    if a > 0.0 || b < 0.0 {
        // Mirror a left-tail interval onto the right.
        let (lo, hi, sign) = if a > 0.0 { (a, b, 1.0) } else { (-b, -a, -1.0) };
        if hi - lo < 1.0 / lo.max(1.0) {
            // Narrow: uniform proposals, accepted with φ(x)/φ(lo).
            loop {
                let x = lo + (hi - lo) * rng.random::<f64>();
                if rng.random::<f64>() <= (-0.5 * (x - lo) * (x + lo)).exp() {
                    return sign * x;
                }
            }
        }
        if lo < 0.5 {
            loop {
                let z: f64 = StandardNormal.sample(rng);
                if z >= lo && z <= hi {
                    return sign * z;
                }
            }
        }
        let lambda = 0.5 * (lo + (lo * lo + 4.0).sqrt());
        loop {
            let e: f64 = Exp1.sample(rng);
            let x = lo + e / lambda;
            if x <= hi && rng.random::<f64>() <= (-0.5 * (x - lambda) * (x - lambda)).exp() {
                return sign * x;
            }
        }
    }
    // The interval holds 0: normal proposals if it holds enough mass, else uniform ones.
    if standard_interval(a, b) > 0.3 {
        loop {
            let z: f64 = StandardNormal.sample(rng);
            if z >= a && z <= b {
                return z;
            }
        }
    }
    loop {
        let x = a + (b - a) * rng.random::<f64>();
        if rng.random::<f64>() <= (-0.5 * x * x).exp() {
            return x;
        }
    }
}

/// A failure frame from the primary's law given T1 <= N (inverse CDF).
struct FailureFrames {
    cdf: Vec<f64>,
}

impl FailureFrames {
    fn new(primary: &FailureTime, n: u64) -> Self {
        let mut acc = 0.0;
        let cdf = (1..=n)
            .map(|k| {
                acc += primary.pmf(k);
                acc
            })
            .collect();
        FailureFrames { cdf }
    }

    fn draw(&self, rng: &mut ChaCha20Rng) -> u64 {
        let total = *self.cdf.last().expect("N >= 1");
        let u: f64 = rng.random::<f64>() * total;
        (self.cdf.partition_point(|&c| c < u) as u64 + 1).min(self.cdf.len() as u64)
    }
}

/// The missed-detection estimator for K from `frames` (None: K = 1).
fn missed(
    problem: &Problem,
    beta: &[f64],
    window: usize,
    threshold: f64,
    frames: Option<&FailureFrames>,
    s: &Sampling<'_>,
    estimator: u64,
) -> Result<(Estimate, BatchRun), CertifyError> {
    let o = s.options;
    let (_, means) = problem.nominal_statistics();
    let n0 = means.len();
    let prefix = if frames.is_some() { window } else { 0 };
    let d = prefix + n0;
    let l = cholesky(&toeplitz(beta, d))
        .ok_or_else(|| CertifyError::Validation("the residual's window covariance is singular".into()))?;
    // The tilt μ = L⁻¹m, m the dominating point x* of the faulty frames (see halfspace_miss_bound) with
    // the prefix at its conditional mean Σ_PF Σ_FF⁻¹ x*.
    let x_star = halfspace_miss_bound(beta, means, threshold)?.dominating_point;
    let l_ff = cholesky(&toeplitz(beta, n0)).ok_or_else(|| CertifyError::Validation("singular fault window".into()))?;
    let y = cholesky_solve(&l_ff, &x_star);
    let shift: Vec<f64> = (0..d)
        .map(|i| if i >= prefix { x_star[i - prefix] } else { (0..n0).map(|f| beta[(prefix + f) - i] * y[f]).sum() })
        .collect();
    let mut full = vec![0.0; d];
    for i in 0..d {
        full[i] = (shift[i] - (0..i).map(|k| l[i][k] * full[k]).sum::<f64>()) / l[i][i];
    }
    // Sequential conditional sampling with a tilt μ (Geweke-Hajivassiliou-Keane, tilted as in Botev's
    // minimax method): z = L u, u_i ~ N(μ_i, 1) truncated to where z_i stays inside its frame's band
    // given z_0 … z_{i-1}; the weight is Π P(band | before) · exp(μ_i²/2 - μ_i u_i).
    let sample_with = |mu: &[f64], rng: &mut ChaCha20Rng| -> f64 {
        let k = frames.map_or(1, |f| f.draw(rng)) as i64;
        let mut u = vec![0.0; d];
        let mut log_weight = 0.0;
        for i in 0..d {
            let c: f64 = (0..i).map(|j| l[i][j] * u[j]).sum();
            let (lo, hi) = if i >= prefix {
                (-threshold - means[i - prefix], threshold - means[i - prefix])
            } else if k - ((prefix - i) as i64) < 1 {
                // Prefix index i is frame k - prefix + i; frames before 1 are not tested.
                (f64::NEG_INFINITY, f64::INFINITY)
            } else {
                (-threshold, threshold)
            };
            let (a, b) = ((lo - c) / l[i][i] - mu[i], (hi - c) / l[i][i] - mu[i]);
            let p = standard_interval(a, b);
            if p <= 0.0 {
                return 0.0;
            }
            u[i] = mu[i] + truncated_normal(rng, a, b);
            log_weight += p.ln() + mu[i] * (0.5 * mu[i] - u[i]);
        }
        log_weight.exp()
    };
    // The tilt: none (plain GHK, exact for independent frames), the full dominating-point tilt, or half
    // of it, whichever has the smallest coefficient of variation on a pilot batch of its own stream.
    let candidates: [Vec<f64>; 3] = [vec![0.0; d], full.iter().map(|v| 0.5 * v).collect(), full];
    let pilot_cv = |c: usize| -> f64 {
        let mut rng = ChaCha20Rng::seed_from_u64(o.seed);
        rng.set_stream((estimator << 40) | (1 << 39) | c as u64);
        let mut s = BatchSums::default();
        for _ in 0..BATCH {
            s.add(sample_with(&candidates[c], &mut rng));
        }
        let e = s.estimate();
        if e.value > 0.0 { e.cv } else { f64::INFINITY }
    };
    let cvs: Vec<f64> = (0..3).map(pilot_cv).collect();
    let best = (0..3).fold(0, |b, c| if cvs[c] < cvs[b] { c } else { b });
    let mu = &candidates[best];
    let sample = |rng: &mut ChaCha20Rng| sample_with(mu, rng);
    let (mut e, batches) = run(s, estimator, &sample);
    widen_by_numerical_error(&mut e, d); // one conditional interval probability per frame of the window
    if frames.is_some() {
        // Healthy frames before K - L are not tested: at most P(alarm there) <= N p1 of M(K) more.
        let p1 = prob_outside(threshold, 0.0, beta[0].sqrt());
        e.bias_allowance = (e.value * problem.frames() as f64 * p1).min(e.value);
        e.ci_low = (e.ci_low - e.bias_allowance).max(0.0);
    }
    Ok((e, batches))
}

/// The elementary operations [`validate`] will take for `samples` samples per
/// estimator: the window covariances' factorisations and one dense
/// triangular product per sample and estimator.
///
/// # Errors
/// Those of [`validate`] about the window.
///
/// [ref: beyond]
pub fn validation_work(problem: &Problem, samples: u64) -> Result<f64, CertifyError> {
    let (window, _) = correlation_window(problem)?;
    let n0 = problem.timing().n0 as f64;
    let (w, s) = (window as f64, samples.div_ceil(BATCH).max(2) as f64 * BATCH as f64);
    let per_sample = (2.0 * w + 1.0).powi(2) / 2.0 + (w + n0).powi(2) + n0 * n0;
    Ok((2.0 * w).powi(3) / 3.0 + 2.0 * (w + n0).powi(3) / 3.0 + s * per_sample)
}

/// Validates the certification at `threshold` by importance sampling (see the module doc).
///
/// # Errors
/// An uncertain residual (validate one Δ at a time: the estimate is for a
/// fixed system), a correlation window above [`MAX_WINDOW`], a singular
/// window covariance, fewer than 2 batches' worth of samples requested is
/// rounded up, a bad threshold.
///
/// [ref: beyond]
pub fn validate(problem: &Problem, threshold: f64, options: &ValidationOptions) -> Result<Validation, CertifyError> {
    validate_observed(problem, threshold, options, None)
}

/// [`validate`], reporting its batches to `progress` (for a progress bar);
/// the result does not depend on it.
///
/// # Errors
/// As [`validate`].
///
/// [ref: beyond]
pub fn validate_observed(
    problem: &Problem,
    threshold: f64,
    options: &ValidationOptions,
    progress: BatchProgress<'_>,
) -> Result<Validation, CertifyError> {
    Ok(validation(problem, threshold, options, &Draws::All, progress)?.0)
}

/// The false alarm estimator of [`validate`] alone, for any zero-mean
/// stationary Gaussian residual given by its autocovariances β_0, β_1, …:
/// P(|r_j| > threshold for some j in 1..=frames), with its 95 % interval,
/// and the correlation window L it used.  Give β_l up to lag
/// [`MAX_WINDOW`] + 1, or up to a lag where |β_l| has fallen below 1e-8 β_0.
/// Reports its batches to `progress`; the result does not depend on it.
///
/// # Errors
/// A threshold that is not positive and finite, β_0 not positive, fewer
/// than 2 frames' worth of lags, a correlation longer than the lags given
/// (or than [`MAX_WINDOW`]), a singular window covariance.
///
/// [ref: beyond]
pub fn estimate_false_alarm(
    beta: &[f64],
    frames: u64,
    threshold: f64,
    options: &ValidationOptions,
    progress: BatchProgress<'_>,
) -> Result<(Estimate, usize), CertifyError> {
    use crate::error::require;
    require(threshold > 0.0 && threshold.is_finite(), "threshold", threshold, "positive and finite")?;
    require(frames >= 1, "frames", frames as f64, "at least 1")?;
    require(options.samples >= 1, "validation samples", options.samples as f64, "at least 1")?;
    require(beta.len() >= 2, "autocovariance lags", beta.len() as f64, "at least 2 (β_0 and β_1)")?;
    require(beta[0] > 0.0 && beta[0].is_finite(), "β_0", beta[0], "positive and finite")?;
    let window = window_of(beta)?;
    let s =
        Sampling { options, draws: &Draws::All, progress, estimators: 1, done: std::sync::atomic::AtomicU64::new(0) };
    Ok((false_alarm(frames, beta, window, threshold, &s)?.0.as_probability(), window))
}

/// One shard of what [`validate`] samples: a contiguous part (shard `index`
/// of `count`, from 0) of every estimator's batches, each batch drawn from
/// its own ChaCha20 stream as in the whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidationPart {
    index: u64,
    count: u64,
    options: ValidationOptions,
    threshold: f64,
    /// The false alarm, M(1) and E[M(K)] estimators' batches.
    estimators: [BatchRun; 3],
}

/// Shard `index` of `count` of [`validate`]'s batches; [`merge_validation`]
/// joins the parts into exactly what [`validate`] returns.
///
/// # Errors
/// As [`validate`]; a relative target (its stopping rule reads the batches
/// in order, so a sharded run draws every batch); `count` = 0 or `index` >= `count`.
///
/// [ref: beyond]
pub fn validate_shard(
    problem: &Problem,
    threshold: f64,
    options: &ValidationOptions,
    index: u64,
    count: u64,
) -> Result<ValidationPart, CertifyError> {
    if options.rel_target.is_some() {
        return Err(CertifyError::Validation(
            "a sharded validation draws every batch: drop the relative target (--validate-rel)".into(),
        ));
    }
    crate::error::require(count >= 1, "shard count", count as f64, "at least 1")?;
    crate::error::require(index < count, "shard index", index as f64, "below the shard count (from 0)")?;
    let (_, estimators) = validation(problem, threshold, options, &Draws::Shard { index, count }, None)?;
    Ok(ValidationPart { index, count, options: *options, threshold, estimators })
}

impl BatchSums {
    /// A batch's sums as they can be: [`BATCH`] weights, each non-negative
    /// and finite, so the sums are finite, non-negative, the largest weight at
    /// most their sum and its square at most the sum of squares.
    fn check(&self) -> Result<(), String> {
        if self.n != BATCH {
            return Err(format!("n = {}: a batch has {BATCH} samples", self.n));
        }
        for (name, v) in [("sum", self.sum), ("sum_sq", self.sum_sq), ("max", self.max)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("{name} = {v}: must be non-negative and finite"));
            }
        }
        if self.max > self.sum || self.max * self.max > self.sum_sq {
            return Err(format!(
                "max = {}: the largest weight must be at most sum = {} and its square at most sum_sq = {}",
                self.max, self.sum, self.sum_sq
            ));
        }
        Ok(())
    }
}

impl ValidationPart {
    /// What one part of the validation of `threshold` with `options` must
    /// hold: its place among `count` >= 1 shards, those options and that
    /// threshold, and per estimator the run's number of batches, its own
    /// batches inside them and every batch's sums in range.
    fn check(&self, threshold: f64, options: &ValidationOptions) -> Result<(), String> {
        if self.count == 0 {
            return Err("count = 0: at least 1 shard".into());
        }
        if self.index >= self.count {
            return Err(format!("index = {}: below the shard count {} (from 0)", self.index, self.count));
        }
        if self.options != *options {
            return Err(format!(
                "options (samples {}, seed {}) differ from the run's (samples {}, seed {})",
                self.options.samples, self.options.seed, options.samples, options.seed
            ));
        }
        if self.threshold.to_bits() != threshold.to_bits() {
            return Err(format!("threshold = {}: the certification's is {threshold}", self.threshold));
        }
        let batches = options.samples.div_ceil(BATCH).max(2);
        for (e, run) in self.estimators.iter().enumerate() {
            if run.total != batches {
                return Err(format!(
                    "estimators[{e}].total = {}: {} samples make {batches} batches",
                    run.total, options.samples
                ));
            }
            if run.first.checked_add(run.sums.len() as u64).is_none_or(|end| end > batches) {
                return Err(format!(
                    "estimators[{e}]: batches {}..{}+{} outside the run's {batches}",
                    run.first,
                    run.first,
                    run.sums.len()
                ));
            }
            for (b, sums) in run.sums.iter().enumerate() {
                sums.check().map_err(|m| format!("estimators[{e}].sums[{b}].{m}"))?;
            }
        }
        Ok(())
    }
}

/// [`validate`]'s result at `threshold` with `options` from all its shards
/// (any order): every estimator's batch sums added in batch order, as the
/// whole run adds them, so the result is the same bit for bit.  Nothing is
/// allocated by a count a part states: the parts are ordered among themselves.
///
/// # Errors
/// No parts; a part of other options, another threshold or shard count, or
/// with sums out of range ([`CertifyError::ShardPart`], naming it and the
/// field); a shard missing or given twice; and those of [`validate`].
///
/// [ref: beyond]
pub fn merge_validation(
    problem: &Problem,
    threshold: f64,
    options: &ValidationOptions,
    parts: &[ValidationPart],
) -> Result<Validation, CertifyError> {
    let refuse = |m: String| Err(CertifyError::Validation(format!("the validation shards do not make one run: {m}")));
    let Some(first) = parts.first() else { return refuse("none given".into()) };
    let count = first.count;
    for (part, p) in parts.iter().enumerate() {
        p.check(threshold, options).map_err(|reason| CertifyError::ShardPart { part, reason })?;
        if p.count != count {
            return Err(CertifyError::ShardPart {
                part,
                reason: format!("count = {}, the first part's is {count}", p.count),
            });
        }
    }
    let mut ordered: Vec<(usize, &ValidationPart)> = parts.iter().enumerate().collect();
    ordered.sort_by_key(|(_, p)| p.index);
    let mut sums: [Vec<BatchSums>; 3] = Default::default();
    for (i, &(part, p)) in ordered.iter().enumerate() {
        match p.index.cmp(&(i as u64)) {
            std::cmp::Ordering::Less => {
                return Err(CertifyError::ShardPart {
                    part,
                    reason: format!("shard {}/{count} is given twice", p.index),
                });
            }
            std::cmp::Ordering::Greater => return refuse(format!("shard {i}/{count} is missing")),
            std::cmp::Ordering::Equal => {}
        }
        for (all, run) in sums.iter_mut().zip(&p.estimators) {
            if run.first != all.len() as u64 {
                return refuse(format!("shard {i}/{count}: its batches do not follow the previous shard's"));
            }
            all.extend(&run.sums);
        }
    }
    if (ordered.len() as u64) < count {
        return refuse(format!("shard {}/{count} is missing", ordered.len()));
    }
    if sums.iter().zip(&first.estimators).any(|(all, run)| all.len() as u64 != run.total) {
        return refuse("the batches do not add up to the run's".into());
    }
    Ok(validation(problem, threshold, options, &Draws::Replay(&sums), None)?.0)
}

/// The validation, drawing (or replaying) batches as `draws` says, and every
/// estimator's batches.
fn validation(
    problem: &Problem,
    threshold: f64,
    options: &ValidationOptions,
    draws: &Draws<'_>,
    progress: BatchProgress<'_>,
) -> Result<(Validation, [BatchRun; 3]), CertifyError> {
    if !problem.model().ranges().is_empty() {
        return Err(CertifyError::Validation(
            "the residual has uncertain parameters; validation estimates one fixed system (drop [uncertainty] or fix Δ)".into(),
        ));
    }
    if problem.persistence().is_some_and(|m| m > 1) {
        return Err(CertifyError::Validation(
            "the estimators are of the threshold test; a persistence rule is not validated (drop decision.persistence)"
                .into(),
        ));
    }
    crate::error::require(
        threshold > 0.0 && threshold.is_finite(),
        "decision.threshold",
        threshold,
        "positive and finite",
    )?;
    crate::error::require(options.samples >= 1, "validation samples", options.samples as f64, "at least 1")?;
    if let Some(r) = options.rel_target {
        crate::error::require(r > 0.0 && r < 1.0, "validation relative error", r, "in (0, 1)")?;
    }
    let (window, beta) = correlation_window(problem)?;
    let n = problem.frames();
    let (primary, backup) = problem.failure_times()?;
    let frames = FailureFrames::new(&primary, n);
    let s = Sampling { options, draws, progress, estimators: 3, done: std::sync::atomic::AtomicU64::new(0) };
    let (fa, fa_runs) = false_alarm(n, &beta, window, threshold, &s)?;
    let (m1, m1_runs) = missed(problem, &beta, window, threshold, None, &s, 2)?;
    let (avg, avg_runs) = missed(problem, &beta, window, threshold, Some(&frames), &s, 3)?;
    // Eq. (16): exact hardware terms, the estimated metrics with their (independent) variances.
    let (q1, q2) = (primary.fails_within(), backup.fails_within());
    let (s1, s2) = (primary.survives(), backup.survives());
    let (c_fa, c_m) = (s1 * q2, q1 * s2);
    let value = q1 * q2 + c_fa * fa.value + c_m * avg.value;
    let se = |e: &Estimate| (e.ci_high - e.value) / Z;
    let half = Z * ((c_fa * se(&fa)).powi(2) + (c_m * se(&avg)).powi(2)).sqrt();
    let p_system = Estimate {
        value,
        ci_low: (value - half).max(q1 * q2),
        ci_high: value + half,
        samples: fa.samples + avg.samples,
        cv: f64::NAN,
        ess: f64::NAN,
        max_weight_share: fa.max_weight_share.max(avg.max_weight_share),
        bias_allowance: c_fa * fa.bias_allowance + c_m * avg.bias_allowance,
        unclamped: None,
    };
    let p_system = Estimate { ci_low: (p_system.ci_low - p_system.bias_allowance).max(q1 * q2), ..p_system };
    // Every estimate is of a probability: clamped to [0, 1] last, P_S,N from the estimators' own numbers.
    let validation = Validation {
        false_alarm: fa.as_probability(),
        missed_detection: m1.as_probability(),
        missed_average: avg.as_probability(),
        p_system: p_system.as_probability(),
        window,
        seed: options.seed,
    };
    Ok((validation, [fa_runs, m1_runs, avg_runs]))
}
