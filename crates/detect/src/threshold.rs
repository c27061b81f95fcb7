//! Memoryless threshold decisions and the up-down counter (seed 000 eq. (14)
//! and Sec. V): d_k = I(|r_k| > ε) and
//! c_{k+1} = c_k + C_up I(|r_k| > ε) − C_down I(|r_k| <= ε), d_k = I(c_k > τ).

use crate::error::{DetectError, invalid, require_positive};

/// d_k = I(|r_k| > ε).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Threshold {
    level: f64,
}

impl Threshold {
    /// The test with threshold ε > 0.
    ///
    /// # Errors
    /// ε not positive and finite.
    ///
    /// [ref: seed000 eq. (10)]
    pub fn new(level: f64) -> Result<Self, DetectError> {
        Ok(Threshold { level: require_positive("threshold ε", level)? })
    }

    /// The decision for one residual sample.
    ///
    /// [ref: seed000 eq. (10)]
    pub fn decide(&self, r: f64) -> bool {
        r.abs() > self.level
    }
}

/// The up-down counter of seed 000 Sec. V, commonly used in avionics.
#[derive(Debug, Clone, PartialEq)]
pub struct UpDownCounter {
    threshold: Threshold,
    up: f64,
    down: f64,
    alarm_level: f64,
    floor: Option<f64>,
    count: f64,
}

impl UpDownCounter {
    /// C_up >= C_down > 0, residual threshold ε > 0, alarm level τ > 0; the
    /// count starts at c_0 = 0.  `floor` bounds the count from below (the
    /// avionics practice; the seed's recurrence has none: `None`).
    ///
    /// # Errors
    /// A parameter outside its domain, or C_up < C_down, or a floor above 0.
    ///
    /// [ref: seed000 Sec. V; seed003 Sec. 5.1.3]
    pub fn new(epsilon: f64, up: f64, down: f64, alarm_level: f64, floor: Option<f64>) -> Result<Self, DetectError> {
        let threshold = Threshold::new(epsilon)?;
        require_positive("C_down", down)?;
        if !(up.is_finite() && up >= down) {
            return Err(invalid("C_up", up, "finite and >= C_down"));
        }
        require_positive("alarm level τ", alarm_level)?;
        if let Some(f) = floor
            && !(f.is_finite() && f <= 0.0)
        {
            return Err(invalid("counter floor", f, "finite and <= 0"));
        }
        Ok(UpDownCounter { threshold, up, down, alarm_level, floor, count: 0.0 })
    }

    /// Feeds r_k: returns d_k = I(c_k > τ) for the count before the update,
    /// then updates the count to c_{k+1}.
    ///
    /// [ref: seed000 Sec. V; seed003 Sec. 5.1.3]
    pub fn step(&mut self, r: f64) -> bool {
        let decision = self.count > self.alarm_level;
        self.count += if self.threshold.decide(r) { self.up } else { -self.down };
        if let Some(f) = self.floor {
            self.count = self.count.max(f);
        }
        decision
    }

    /// The current count c_k.
    ///
    /// [ref: support]
    pub fn count(&self) -> f64 {
        self.count
    }

    /// Resets c to 0.
    ///
    /// [ref: support]
    pub fn reset(&mut self) {
        self.count = 0.0;
    }

    /// The exact probability that d_j = 1 for some j <= k when the
    /// exceedances I(|r_k| > ε) are independent with probability `p_exceed`
    /// (a white residual), for k = 0..steps: the counter is then a Markov
    /// chain on the lattice {c_0 + m C_up − n C_down}, propagated exactly with
    /// the alarm state absorbing.  Needs C_up/C_down rational with a small
    /// common unit (both integers here after scaling by `unit`) and a floor.
    ///
    /// The floor is a departure from the paper: the up-down counter's
    /// recurrence (Wheeler, Seiler, Packard & Balas, Sec. V) has none, its
    /// count can fall without limit and its chain has infinitely many
    /// states.  The exact false alarm computed here is that of the floored
    /// counter (the avionics practice); with a floor far below 0 the two agree
    /// to within the probability that the count ever reaches the floor.
    ///
    /// # Errors
    /// No floor, p outside [0, 1], a unit that is not positive and finite,
    /// C_up, C_down, τ, floor not integer multiples of `unit`, more than 1e6
    /// lattice states, or steps from 1e8 on (or steps × states above 1e11).
    ///
    /// [ref: seed000 Sec. V; beyond]
    pub fn first_alarm_probabilities(&self, p_exceed: f64, steps: usize, unit: f64) -> Result<Vec<f64>, DetectError> {
        if !(0.0..=1.0).contains(&p_exceed) {
            return Err(invalid("exceedance probability", p_exceed, "in [0, 1]"));
        }
        if !(unit > 0.0 && unit.is_finite()) {
            return Err(invalid("lattice unit", unit, "positive and finite"));
        }
        let floor =
            self.floor.ok_or(invalid("counter floor", f64::NAN, "set (the exact chain needs a finite lattice)"))?;
        let lattice = |x: f64, name: &'static str| -> Result<i64, DetectError> {
            let k = (x / unit).round();
            if (k * unit - x).abs() > 1e-9 * unit.max(x.abs()) || k.abs() > 1e6 {
                return Err(invalid(name, x, "an integer multiple of the lattice unit (up to 1e6 units)"));
            }
            Ok(k as i64)
        };
        let (up, down, tau, lo) = (
            lattice(self.up, "C_up")?,
            lattice(self.down, "C_down")?,
            lattice(self.alarm_level, "τ")?,
            lattice(floor, "floor")?,
        );
        // Live states: lo ..= tau (c > tau means alarm: absorbed).
        let size = (tau - lo + 1) as usize;
        // The result holds steps + 1 values and the propagation costs steps × states.
        if steps >= 100_000_000 || steps as f64 * size as f64 > 1e11 {
            return Err(invalid(
                "steps",
                steps as f64,
                "below 1e8, with steps × lattice states at most 1e11 (the exact chain's cost)",
            ));
        }
        let mut prob = vec![0.0; size];
        prob[(-lo) as usize] = 1.0;
        let mut alarmed = 0.0;
        let mut out = Vec::with_capacity(steps + 1);
        for _ in 0..=steps {
            out.push(alarmed);
            let mut next = vec![0.0; size];
            for (i, &p) in prob.iter().enumerate() {
                if p == 0.0 {
                    continue;
                }
                let c = lo + i as i64;
                let (cu, cd) = (c + up, (c - down).max(lo));
                if cu > tau {
                    alarmed += p * p_exceed;
                } else {
                    next[(cu - lo) as usize] += p * p_exceed;
                }
                next[(cd - lo) as usize] += p * (1.0 - p_exceed);
            }
            prob = next;
        }
        // out[k] = P(c_j > τ for some j <= k) = P(d_j = 1 for some j <= k).
        Ok(out)
    }
}
