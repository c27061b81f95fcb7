//! Monte Carlo estimates with confidence intervals, for cross-checking the
//! analytic probabilities of fdcert (false alarm, detection, isolation) and
//! for detection delays.  Trial t draws from ChaCha20 seeded with (seed, t),
//! so a run is reproducible and any trial can be replayed alone.

use crate::error::{DetectError, invalid};
use fdcert_gauss::norm_isf;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use statrs::distribution::{Beta, ContinuousCDF};

/// k successes in n trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Proportion {
    /// Successes.
    pub successes: u64,
    /// Trials.
    pub trials: u64,
}

/// z with P(|Z| > z) = 1 − confidence ([`norm_isf`] of the half tail).
fn two_sided_z(confidence: f64) -> Result<f64, DetectError> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(invalid("confidence", confidence, "in (0, 1)"));
    }
    norm_isf(0.5 * (1.0 - confidence)).map_err(|_| invalid("confidence", confidence, "in (0, 1)"))
}

impl Proportion {
    /// k/n.
    ///
    /// [ref: support]
    pub fn estimate(&self) -> f64 {
        self.successes as f64 / self.trials as f64
    }

    /// Wilson's score interval at `confidence` (e.g. 0.999).
    ///
    /// # Errors
    /// No trials, or a confidence outside (0, 1).
    ///
    /// [ref: beyond]
    pub fn wilson(&self, confidence: f64) -> Result<(f64, f64), DetectError> {
        let z = two_sided_z(confidence)?;
        if self.trials == 0 {
            return Err(invalid("trials", 0.0, "at least 1"));
        }
        let (k, n) = (self.successes as f64, self.trials as f64);
        let p = k / n;
        let den = 1.0 + z * z / n;
        let centre = (p + z * z / (2.0 * n)) / den;
        let half = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / den;
        Ok(((centre - half).max(0.0), (centre + half).min(1.0)))
    }

    /// The exact (Clopper–Pearson) interval at two-sided `confidence`: Beta
    /// quantiles, and at 0 or n successes their closed forms 1 − a^{1/n} and
    /// a^{1/n} (a = (1 − confidence)/2).  It is conservative at every count:
    /// a test sums the binomial probabilities of the counts whose interval
    /// covers p and finds at least the confidence, for p down to 3.5e-5
    /// (where Wilson's interval is not: one event in 2000 runs puts its lower
    /// end above p = 3.5e-5 at confidence 1 − 0.05/44).
    ///
    /// # Errors
    /// No trials, more successes than trials, or a confidence outside (0, 1).
    ///
    /// [ref: beyond]
    pub fn clopper_pearson(&self, confidence: f64) -> Result<(f64, f64), DetectError> {
        two_sided_z(confidence)?;
        if self.trials == 0 {
            return Err(invalid("trials", 0.0, "at least 1"));
        }
        if self.successes > self.trials {
            return Err(invalid("successes", self.successes as f64, "at most the trials"));
        }
        let (k, n) = (self.successes as f64, self.trials as f64);
        let a = 0.5 * (1.0 - confidence);
        // Both shapes are positive for 0 < k < n, the only counts that reach Beta.
        let quantile = |shape_a: f64, shape_b: f64, p: f64| {
            Beta::new(shape_a, shape_b).map_err(|_| invalid("successes", k, "<= trials")).map(|b| b.inverse_cdf(p))
        };
        let lo = match self.successes {
            0 => 0.0,
            s if s == self.trials => a.powf(1.0 / n),
            _ => quantile(k, n - k + 1.0, a)?,
        };
        let hi = match self.successes {
            s if s == self.trials => 1.0,
            0 => -(a.ln() / n).exp_m1(),
            _ => quantile(k + 1.0, n - k, 1.0 - a)?,
        };
        Ok((lo, hi))
    }
}

/// Runs `trials` independent trials of `event` (trial t gets its own
/// ChaCha20 stream from (seed, t)) and counts the true outcomes.
///
/// [ref: beyond]
pub fn estimate_probability<F>(trials: u64, seed: u64, mut event: F) -> Proportion
where
    F: FnMut(&mut ChaCha20Rng) -> bool,
{
    let mut successes = 0;
    for t in 0..trials {
        let mut rng = trial_rng(seed, t);
        successes += u64::from(event(&mut rng));
    }
    Proportion { successes, trials }
}

/// The generator of trial `t` of a run seeded with `seed`.
///
/// [ref: beyond]
pub fn trial_rng(seed: u64, t: u64) -> ChaCha20Rng {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    rng.set_stream(t);
    rng
}

/// Mean and standard error of a sample (detection delays, event times).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleMean {
    /// The mean.
    pub mean: f64,
    /// Its standard error s/√n.
    pub standard_error: f64,
    /// n.
    pub count: usize,
}

/// See [`SampleMean`].
///
/// # Errors
/// Fewer than two values.
///
/// [ref: beyond]
pub fn sample_mean(values: &[f64]) -> Result<SampleMean, DetectError> {
    if values.len() < 2 {
        return Err(invalid("sample size", values.len() as f64, "at least 2"));
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    Ok(SampleMean { mean, standard_error: (var / n).sqrt(), count: values.len() })
}
