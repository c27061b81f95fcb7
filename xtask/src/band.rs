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
        let q = |f: f64| {
            let x = f * (values.len() - 1) as f64;
            let (i, t) = (x.floor() as usize, x - x.floor());
            values[i] + t * (values[(i + 1).min(values.len() - 1)] - values[i])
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
