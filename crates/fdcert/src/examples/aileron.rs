//! The aileron fault detection example of seed 001, Sec. V: the roll mode
//! G0(z) = -0.0161/(z - 0.9878) at 100 Hz with a 10 % real gain uncertainty
//! at the input (W_u = 0.1, δ ∈ [-1, 1]), proportional control u = K(h - y)
//! with K = -5 and h = 0, sensor noise v ~ N(0, 1), a gust disturbance
//! w = 0.5/(z - 0.995) e with e ~ N(0, 1.3) (1.3 read as a variance,
//! docs/papers/seed001.md R7), and the parity residual r = y - G0 u, thresholded at
//! T = 45 over N = 3.6e5 frames (one hour).
//!
//! # Where the disturbance enters
//! The paper's block diagrams (Figs. 1-3) are lost, and the text does not
//! say where w enters the loop.  Three readings are possible:
//!
//! | reading | plant output | worst δ | sampled extended bound at worst δ |
//! |---|---|---|---|
//! | [`DisturbanceEntry::BeforeUncertainty`] | G0 (1 + δ W_u)(u + w) | **δ = 1** | 9.2e-7 |
//! | [`DisturbanceEntry::AfterUncertainty`] | G0 ((1 + δ W_u) u + w) | δ = -1 | 2.6e-5 |
//! | [`DisturbanceEntry::AtOutput`] | G0 (1 + δ W_u) u + w | δ = -1 | 2.1e-7 |
//!
//! The paper states that the worst case is δ = 1 (and that α_N^(2) is very
//! tight because the envelope's upper edge is the δ = 1 spectrum).  Only the
//! first reading gives that, so [`PAPER_READING`] is
//! [`DisturbanceEntry::BeforeUncertainty`]: the gust acts on the aileron
//! command path ahead of the uncertain actuator gain, as a multiplicative
//! input uncertainty on the plant input (u + w) would have it.  The table's
//! numbers are recomputed by `cargo xtask reproduce` (seed001 section).
//!
//! # The interconnection M
//! States: x_g (plant), x_m (the parity equation's copy of G0), x_w (gust).
//! Inputs: [w_Δ, n_1, n_2] with w_Δ = δ z the uncertainty channel and n_1,
//! n_2 unit white noise (e = √1.3 n_1, v = n_2).  Outputs: [z, r].  With
//! y = -0.0161 x_g + v (+ w at the output), u = -K y and w = 0.5 x_w:
//! x_g⁺ = 0.9878 x_g + p + w_Δ where p is the plant input before the
//! uncertainty (u + w, or u), z = W_u p, x_m⁺ = 0.9878 x_m + u,
//! x_w⁺ = 0.995 x_w + √1.3 n_1, r = y + 0.0161 x_m.  With K = -5 the
//! closed loop pole is 0.9878 + 0.0161 K (1 + δ W_u) ∈ [0.899, 0.915]: stable
//! for every δ (u = K(y - h) would put it at 1.07).

use fdcert_linsys::{LinsysError, StateSpace, UncertainSystem, faer::Mat};

/// Where the gust disturbance w enters the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceEntry {
    /// At the plant input, ahead of the uncertain gain: G0 (1 + δ W_u)(u + w).
    BeforeUncertainty,
    /// At the plant input, after the uncertain gain: G0 ((1 + δ W_u) u + w).
    AfterUncertainty,
    /// At the plant output: G0 (1 + δ W_u) u + w.
    AtOutput,
}

impl DisturbanceEntry {
    /// All three readings, the paper's first.
    pub const ALL: [DisturbanceEntry; 3] = [Self::BeforeUncertainty, Self::AfterUncertainty, Self::AtOutput];

    /// A short name for tables and spec files.
    ///
    /// [ref: support]
    pub fn name(self) -> &'static str {
        match self {
            Self::BeforeUncertainty => "plant input, before the uncertain gain",
            Self::AfterUncertainty => "plant input, after the uncertain gain",
            Self::AtOutput => "plant output",
        }
    }
}

/// The reading that agrees with what seed 001 states about its result.
pub const PAPER_READING: DisturbanceEntry = DisturbanceEntry::BeforeUncertainty;

/// The parameters of the aileron example.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AileronExample {
    /// Pole of G0.
    pub plant_pole: f64,
    /// Numerator of G0 (roll rate per unit aileron).
    pub plant_gain: f64,
    /// Uncertainty weight W_u.
    pub uncertainty_weight: f64,
    /// Range of the real gain uncertainty δ.
    pub delta_range: (f64, f64),
    /// Proportional controller gain K in u = K(h - y).
    pub controller_gain: f64,
    /// Pole of the gust filter.
    pub gust_pole: f64,
    /// Numerator of the gust filter.
    pub gust_gain: f64,
    /// Variance of the gust filter's innovation.
    pub gust_innovation_variance: f64,
    /// Variance of the sensor noise v.
    pub sensor_noise_variance: f64,
    /// Threshold T of |r| > T.
    pub threshold: f64,
    /// Frames per hour at 100 Hz.
    pub frames: u64,
    /// Sample time, s.
    pub dt: f64,
}

/// Seed 001, Sec. V.
pub const PAPER: AileronExample = AileronExample {
    plant_pole: 0.9878,
    plant_gain: -0.0161,
    uncertainty_weight: 0.1,
    delta_range: (-1.0, 1.0),
    controller_gain: -5.0,
    gust_pole: 0.995,
    gust_gain: 0.5,
    gust_innovation_variance: 1.3,
    sensor_noise_variance: 1.0,
    threshold: 45.0,
    frames: 360_000,
    dt: 0.01,
};

impl AileronExample {
    /// The interconnection M (inputs [w_Δ, n_1, n_2], outputs [z, r]) for one reading.
    ///
    /// # Errors
    /// A non-finite parameter, or a negative variance.
    ///
    /// [ref: seed001 Sec. V]
    pub fn m(&self, entry: DisturbanceEntry) -> Result<StateSpace, LinsysError> {
        for (name, v) in [
            ("gust_innovation_variance", self.gust_innovation_variance),
            ("sensor_noise_variance", self.sensor_noise_variance),
        ] {
            if v.is_nan() || v < 0.0 {
                return Err(LinsysError::InvalidParameter { name, value: v, expected: "a variance >= 0" });
            }
        }
        let (e, v) = (self.gust_innovation_variance.sqrt(), self.sensor_noise_variance.sqrt());
        let (g, k, wu) = (self.plant_gain, self.controller_gain, self.uncertainty_weight);
        // Rows over the state [x_g, x_m, x_w] and the input [w_Δ, n_1, n_2].
        let gust = [0.0, 0.0, self.gust_gain];
        let y_state = [g, 0.0, if entry == DisturbanceEntry::AtOutput { self.gust_gain } else { 0.0 }];
        let y_input = [0.0, 0.0, v];
        let u_state = y_state.map(|c| -k * c);
        let u_input = y_input.map(|c| -k * c);
        // p: the plant input ahead of the uncertain gain; q: what reaches the plant besides p and w_Δ.
        let (p_state, q_state) = match entry {
            DisturbanceEntry::BeforeUncertainty => ([0, 1, 2].map(|i| u_state[i] + gust[i]), [0.0; 3]),
            DisturbanceEntry::AfterUncertainty => (u_state, gust),
            DisturbanceEntry::AtOutput => (u_state, [0.0; 3]),
        };
        let a = Mat::from_fn(3, 3, |i, j| match i {
            0 => f64::from(u8::from(j == 0)) * self.plant_pole + p_state[j] + q_state[j],
            1 => f64::from(u8::from(j == 1)) * self.plant_pole + u_state[j],
            _ => f64::from(u8::from(j == 2)) * self.gust_pole,
        });
        let b = Mat::from_fn(3, 3, |i, j| match (i, j) {
            (0, 0) => 1.0,
            (0, _) | (1, _) => u_input[j],
            (2, 1) => e,
            _ => 0.0,
        });
        let c =
            Mat::from_fn(2, 3, |i, j| if i == 0 { wu * p_state[j] } else { y_state[j] - if j == 1 { g } else { 0.0 } });
        let d = Mat::from_fn(2, 3, |i, j| if i == 0 { wu * u_input[j] } else { y_input[j] });
        StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)?
            .with_inputs(&[("w_delta", 1), ("noise", 2)])?
            .with_outputs(&[("z", 1), ("r", 1)])
    }

    /// Δ ⋆ M with δ over [`AileronExample::delta_range`].
    ///
    /// # Errors
    /// As [`AileronExample::m`], and a bad range.
    ///
    /// [ref: seed001 Sec. V]
    pub fn system(&self, entry: DisturbanceEntry) -> Result<UncertainSystem, LinsysError> {
        UncertainSystem::new(self.m(entry)?, &[self.delta_range])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_loop_pole_is_as_derived() {
        for entry in DisturbanceEntry::ALL {
            let sys = PAPER.system(entry).unwrap();
            for d in [-1.0, 0.0, 1.0] {
                let cl = sys.at(&[d]).unwrap();
                let eig = cl.a().eigenvalues().unwrap();
                let mut re: Vec<f64> = eig.iter().map(|z| z.re).collect();
                re.sort_by(f64::total_cmp);
                let pole = 0.9878 + 0.0161 * -5.0 * (1.0 + 0.1 * d);
                assert!(re.iter().any(|&r| (r - pole).abs() < 1e-12), "{entry:?} δ={d}: {re:?} vs {pole}");
                assert!(eig.iter().all(|z| z.im.abs() < 1e-12));
            }
        }
    }

    #[test]
    fn residual_variance_by_hand_at_the_nominal_model() {
        // δ = 0: r = y - G0 u = G0 (u + w) + v - G0 u = G0 w + v for the first
        // two readings: the loop drops out of r.  G0 w as its own chain:
        // x_w⁺ = 0.995 x_w + √1.3 n, x⁺ = 0.9878 x + 0.5 x_w, G0 w = -0.0161 x.
        let chain = StateSpace::new(
            fdcert_linsys::faer::mat![[0.995, 0.0], [0.5, 0.9878]].as_ref(),
            fdcert_linsys::faer::mat![[1.3f64.sqrt()], [0.0]].as_ref(),
            fdcert_linsys::faer::mat![[0.0, -0.0161]].as_ref(),
            fdcert_linsys::faer::mat![[0.0]].as_ref(),
            0.01,
        )
        .unwrap();
        let g0w = fdcert_linsys::autocovariances(&chain, 0).unwrap()[0][(0, 0)];
        for entry in [DisturbanceEntry::BeforeUncertainty, DisturbanceEntry::AfterUncertainty] {
            let beta = PAPER.system(entry).unwrap().residual_autocovariances(&[0.0], 0).unwrap();
            assert!((beta[0] - (g0w + 1.0)).abs() < 1e-12 * beta[0], "{entry:?}: {} vs {}", beta[0], g0w + 1.0);
        }
    }
}
