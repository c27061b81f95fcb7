//! The distribution of a statistic over seeded random draws, for published
//! values that came from the authors' own (unreplayable) draws: a published
//! value passes when it lies inside the 1-99 % band.

/// The 1, 50 and 99 % points of a sample (linear interpolation between order statistics).
#[derive(Debug, Clone, Copy)]
pub struct Band {
    pub lo: f64,
    pub median: f64,
    pub hi: f64,
}

impl Band {
    pub fn of(mut values: Vec<f64>) -> Band {
        values.sort_by(f64::total_cmp);
        // Values may include +∞ (a run without the event): never 0·∞.
        let q = |f: f64| {
            let x = f * (values.len() - 1) as f64;
            let (i, t) = (x.floor() as usize, x - x.floor());
            let next = values[(i + 1).min(values.len() - 1)];
            if t == 0.0 || next == values[i] { values[i] } else { values[i] + t * (next - values[i]) }
        };
        Band { lo: q(0.01), median: q(0.5), hi: q(0.99) }
    }

    pub fn contains(&self, x: f64) -> bool {
        (self.lo..=self.hi).contains(&x)
    }

    pub fn show(&self) -> String {
        format!("1-99 %: [{:.3e}, {:.3e}], median {:.3e}", self.lo, self.hi, self.median)
    }
}

/// The percentage of `values` below `x` (where the published value sits in the draws).
pub fn percentile(values: impl Iterator<Item = f64>, x: f64) -> String {
    let (mut below, mut n) = (0usize, 0usize);
    for v in values {
        below += usize::from(v < x);
        n += 1;
    }
    format!("{:.1} %", 100.0 * below as f64 / n as f64)
}

/// The angle between two vectors up to sign, in [0, π/2] (checks and models
/// are defined up to a sign and a scale).
pub fn angle_up_to_sign(a: &[f64], b: &[f64]) -> f64 {
    let (na, nb) = (a.iter().map(|x| x * x).sum::<f64>().sqrt(), b.iter().map(|x| x * x).sum::<f64>().sqrt());
    (a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>().abs() / (na * nb)).min(1.0).acos()
}

/// How an angle between two vectors is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleRange {
    /// In [0, π/2]: v and −v are the same direction.
    UpToSign,
    /// In [0, π].
    Signed,
}

/// The probability that a uniformly random direction in R^dim lies within
/// `angle` of a fixed one: ∫₀^angle sin^(dim−2) φ dφ over the same integral
/// to the largest angle, π/2 or π (Simpson's rule, 2000 panels).
pub fn random_direction_within(angle: f64, dim: usize, range: AngleRange) -> f64 {
    let top = match range {
        AngleRange::UpToSign => std::f64::consts::FRAC_PI_2,
        AngleRange::Signed => std::f64::consts::PI,
    };
    let integral = |upper: f64| {
        let n = 2000;
        let h = upper / n as f64;
        let f = |phi: f64| phi.sin().powi(dim as i32 - 2);
        let inner: f64 = (1..n).map(|i| f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
        (f(0.0) + inner + f(upper)) * h / 3.0
    };
    (integral(angle.clamp(0.0, top)) / integral(top)).min(1.0)
}

/// Above this chance that a random direction passes, an angle check is not judged.
const UNINFORMATIVE: f64 = 0.01;

/// The verdict of "the published vector's angle to the population's is at most
/// the 99 % point of the seeded draws' angles": not judged when that band is so
/// wide that a random direction in R^dim would pass with probability above 1 %.
pub fn angle_verdict(got: f64, angles: &Band, dim: usize, range: AngleRange) -> (crate::report::Verdict, String) {
    let chance = random_direction_within(angles.hi, dim, range);
    if chance > UNINFORMATIVE {
        (
            crate::report::Verdict::NotJudged,
            format!(
                "uninformative band: a random direction in R^{dim} is within {:.3} rad with probability {chance:.2} \
                 (pass under the band: {})",
                angles.hi,
                got <= angles.hi
            ),
        )
    } else {
        (crate::report::Verdict::of(got <= angles.hi), String::new())
    }
}
