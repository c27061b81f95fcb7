//! The pitot-static probe example of seed 000, Sec. IV: airspeed and
//! altitude derived from total and static pressure, a washout-filtered
//! comparison of the derived altitude with the integral of V sin γ, and
//! bias faults of the two pressure channels.
//!
//! # Readings (docs/papers/seed000.md)
//! - q_t = q_s = 1.389e-7 per step as printed; the paper calls this an MTTF of
//!   1000 h, but at Δt = 0.05 s 1 - exp(-Δt/1000 h) = 1.389e-8 (1.389e-7 is 100 h).
//!   The printed q is used; [`PitotExample::q_from_mttf`] gives the other.
//! - h(t) = h(0) + ∫ V sin γ dτ (the printed right-hand side drops h(0)); the
//!   filter state starts at η(0) = h(0), so the residual starts at zero mean.
//! - The sensor noise v is a discrete sequence held over each step (eq. (15)
//!   feeds it to r directly; continuous white noise there would have infinite
//!   variance).
//! - Discretisation of the per-step system: zero-order hold of the held inputs
//!   (exact for them; the default) or forward Euler; they differ in P^D by up
//!   to ~1e-2 at 20 min (docs/papers/seed000.md R5), so every output records which.

use fdcert_faultchain::{Activity, Detector, FailureLaw, FaultChainError, FaultComponent, FaultSignal};
use fdcert_linsys::{LinsysError, LtvSystem, faer::Mat};

/// Troposphere constants of φ (seed 000 Sec. IV-A).
pub const C1: f64 = 44_331.0;
/// Exponent of the altitude law.
pub const C2: f64 = 0.1903;
/// Airspeed constant, m/s.
pub const C3: f64 = 760.427;
/// Exponent of the airspeed law.
pub const C4: f64 = 2.0 / 7.0;
/// Sea-level pressure, Pa.
pub const P0: f64 = 101_325.0;

/// The largest airspeed, m/s: the speed of sound at sea level, C3/√5 (φ's
/// airspeed law is the subsonic one of a pitot tube).
const MAX_AIRSPEED: f64 = 340.07;

/// How the continuous system (15) becomes a per-step discrete one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Discretization {
    /// Zero-order hold: η⁺ = e^{-aΔt} η + (1 - e^{-aΔt})/a · [sin γ, a] w (exact for inputs held over the step).
    ZeroOrderHold,
    /// Forward Euler: η⁺ = (1 - aΔt) η + Δt [sin γ, a] w.
    ForwardEuler,
}

impl Discretization {
    /// The name used in outputs.
    ///
    /// [ref: support]
    pub fn name(self) -> &'static str {
        match self {
            Self::ZeroOrderHold => "zero-order hold",
            Self::ForwardEuler => "forward Euler",
        }
    }
}

/// φ(p_t, p_s) = (V, h): indicated airspeed and pressure altitude.
///
/// [ref: seed000 Sec. IV]
pub fn phi(p_t: f64, p_s: f64) -> [f64; 2] {
    let pd = p_t - p_s;
    let v = pd.signum() * C3 * ((pd / P0 + 1.0).powf(C4) - 1.0).abs().sqrt();
    [v, C1 * (1.0 - (p_s / P0).powf(C2))]
}

/// The Jacobian Dφ(p_t, p_s), rows (V, h), columns (p_t, p_s), on the branch p_t > p_s.
///
/// [ref: seed000 Sec. IV]
pub fn phi_jacobian(p_t: f64, p_s: f64) -> [[f64; 2]; 2] {
    let x = (p_t - p_s) / P0 + 1.0;
    let inner = x.powf(C4) - 1.0;
    let dv = C3 * 0.5 / inner.sqrt() * C4 * x.powf(C4 - 1.0) / P0;
    let dh = -C1 * C2 * (p_s / P0).powf(C2 - 1.0) / P0;
    [[dv, -dv], [0.0, dh]]
}

/// The pressures that give airspeed `v` and altitude `h` (φ inverted).
///
/// [ref: seed000 Sec. IV]
pub fn pressures(v: f64, h: f64) -> (f64, f64) {
    let p_s = P0 * (1.0 - h / C1).powf(1.0 / C2);
    let p_d = P0 * ((1.0 + (v / C3).powi(2)).powf(1.0 / C4) - 1.0);
    (p_s + p_d, p_s)
}

/// The parameters of the example.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitotExample {
    /// Sample time Δt, s.
    pub dt: f64,
    /// Airspeed, m/s.
    pub airspeed: f64,
    /// Flight path angle, degrees.
    pub gamma_deg: f64,
    /// Initial altitude, m.
    pub h0: f64,
    /// Washout filter corner a, 1/s.
    pub washout: f64,
    /// Total-pressure bias b_t, Pa.
    pub bias_total: f64,
    /// Static-pressure bias b_s, Pa.
    pub bias_static: f64,
    /// Variance of each pressure channel's noise, Pa².
    pub noise_variance: f64,
    /// Per-step failure probability of each channel.
    pub q: f64,
    /// Discretisation of eq. (15).
    pub discretization: Discretization,
}

/// Seed 000 Sec. IV-C (a = 0.003, the value of Figs. 6-7).
pub const PAPER: PitotExample = PitotExample {
    dt: 0.05,
    airspeed: 45.0,
    gamma_deg: 0.5,
    h0: 200.0,
    washout: 0.003,
    bias_total: -40.0,
    bias_static: 50.0,
    noise_variance: 0.297,
    q: 1.389e-7,
    discretization: Discretization::ZeroOrderHold,
};

/// The combined system and its inputs over a horizon.
pub struct PitotModel {
    /// η⁺ = A η + B [u; n; f], r = C η + D [u; n; f]: inputs u = (V, h) (2),
    /// unit noise n (2; v = σ n), faults f = (f_t, f_s) (2).
    pub system: LtvSystem,
    /// u_k = φ(p_t,k, p_s,k), columns k = 0..=horizon.
    pub known_input: Mat<f64>,
    /// η_0 = h(0).
    pub x0: Vec<f64>,
}

impl PitotModel {
    /// The detector with its input partition: u = inputs 0..2, noise 2..4, faults 4..6.
    ///
    /// [ref: seed000 Sec. IV]
    pub fn detector(&self) -> Detector<'_, LtvSystem> {
        Detector {
            system: &self.system,
            known: 0..2,
            noise: 2..4,
            fault: 4..6,
            x0: self.x0.clone(),
            known_input: self.known_input.clone(),
        }
    }
}

impl PitotExample {
    /// The q an MTTF of `hours` gives at this Δt (1000 h: 1.389e-8).
    ///
    /// [ref: seed000 Sec. IV]
    pub fn q_from_mttf(&self, hours: f64) -> Result<f64, FaultChainError> {
        Ok(FailureLaw::from_mttf(hours * 3600.0, self.dt)?.per_step().expect("geometric"))
    }

    /// The climbing trajectory at step k: (p_t, p_s), with h = h0 + V sin γ · kΔt.
    ///
    /// [ref: seed000 Sec. IV]
    pub fn trajectory(&self, k: usize) -> (f64, f64) {
        let h = self.h0 + self.airspeed * self.gamma_deg.to_radians().sin() * k as f64 * self.dt;
        pressures(self.airspeed, h)
    }

    /// The per-step system of eq. (15) over k = 0..=horizon.
    ///
    /// # Errors
    /// Non-positive Δt, washout or noise variance, an airspeed outside
    /// (0, 340.07] m/s (subsonic), or a trajectory whose altitude leaves
    /// φ's domain within the horizon.
    ///
    /// [ref: seed000 eq. (15)]
    pub fn model(&self, horizon: usize) -> Result<PitotModel, LinsysError> {
        for (name, v) in [("dt", self.dt), ("washout", self.washout), ("noise_variance", self.noise_variance)] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(LinsysError::InvalidParameter { name, value: v, expected: "positive and finite" });
            }
        }
        if !(self.airspeed > 0.0 && self.airspeed <= MAX_AIRSPEED) {
            return Err(LinsysError::InvalidParameter {
                name: "airspeed",
                value: self.airspeed,
                expected: "in (0, 340.07] m/s (φ's airspeed law is subsonic: at most the speed of sound at sea level)",
            });
        }
        if self.gamma_deg.is_nan() || self.gamma_deg.abs() >= 90.0 {
            return Err(LinsysError::InvalidParameter {
                name: "gamma_deg",
                value: self.gamma_deg,
                expected: "a flight-path angle in (-90, 90) degrees",
            });
        }
        // The altitude is linear in k: its ends bound it.
        let end = self.h0 + self.airspeed * self.gamma_deg.to_radians().sin() * horizon as f64 * self.dt;
        for (name, h) in [("h0", self.h0), ("the altitude at the horizon, h0 + V sin γ · horizon · dt", end)] {
            if h.is_nan() || h.abs() >= C1 {
                return Err(LinsysError::InvalidParameter {
                    name,
                    value: h,
                    expected: "in (-44331, 44331) m (C1: where φ's static pressure stays positive)",
                });
            }
        }
        let (a, dt) = (self.washout, self.dt);
        let (decay, gain) = match self.discretization {
            Discretization::ZeroOrderHold => ((-a * dt).exp(), -(-a * dt).exp_m1() / a),
            Discretization::ForwardEuler => (1.0 - a * dt, dt),
        };
        let sg = self.gamma_deg.to_radians().sin();
        let row = [sg * gain, a * gain]; // gain · [sin γ, a]
        let sigma = self.noise_variance.sqrt();
        let mut steps = Vec::with_capacity(horizon + 1);
        let mut known = Mat::zeros(2, horizon + 1);
        for k in 0..=horizon {
            let (pt, ps) = self.trajectory(k);
            let u = phi(pt, ps);
            known[(0, k)] = u[0];
            known[(1, k)] = u[1];
            let j = phi_jacobian(pt, ps);
            // Columns: u (identity), n (Φ σ), f (Φ).
            let cols: [[f64; 2]; 6] = [
                [1.0, 0.0],
                [0.0, 1.0],
                [j[0][0] * sigma, j[1][0] * sigma],
                [j[0][1] * sigma, j[1][1] * sigma],
                [j[0][0], j[1][0]],
                [j[0][1], j[1][1]],
            ];
            let b = Mat::from_fn(1, 6, |_, c| row[0] * cols[c][0] + row[1] * cols[c][1]);
            let d = Mat::from_fn(1, 6, |_, c| cols[c][1]);
            steps.push([Mat::from_fn(1, 1, |_, _| decay), b, Mat::from_fn(1, 1, |_, _| -1.0), d]);
        }
        Ok(PitotModel { system: LtvSystem::new(steps)?, known_input: known, x0: vec![self.h0] })
    }

    /// The two components: total-pressure and static-pressure bias faults.
    ///
    /// # Errors
    /// A q outside [0, 1].
    ///
    /// [ref: seed000 Sec. IV]
    pub fn components(&self) -> Result<Vec<FaultComponent>, FaultChainError> {
        Ok(vec![
            FaultComponent {
                name: "total pressure (f_t)".into(),
                law: FailureLaw::geometric(self.q)?,
                signal: FaultSignal::Bias(vec![self.bias_total, 0.0]),
                activity: Activity::Permanent,
            },
            FaultComponent {
                name: "static pressure (f_s)".into(),
                law: FailureLaw::geometric(self.q)?,
                signal: FaultSignal::Bias(vec![0.0, self.bias_static]),
                activity: Activity::Permanent,
            },
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_inverts_and_its_jacobian_matches_differences() {
        let (pt, ps) = pressures(45.0, 200.0);
        let [v, h] = phi(pt, ps);
        assert!((v - 45.0).abs() < 1e-9 && (h - 200.0).abs() < 1e-7, "{v} {h}");
        let j = phi_jacobian(pt, ps);
        for (col, (dt, ds)) in [(1.0e-3, 0.0), (0.0, 1.0e-3)].into_iter().enumerate() {
            let (a, b) = (phi(pt + dt, ps + ds), phi(pt - dt, ps - ds));
            for row in 0..2 {
                let fd = (a[row] - b[row]) / 2e-3;
                assert!(
                    (fd - j[row][col]).abs() < 1e-7 * fd.abs().max(1e-3),
                    "∂φ{row}/∂p{col}: {fd} vs {}",
                    j[row][col]
                );
            }
        }
    }

    #[test]
    fn mttf_reading() {
        let q = PAPER.q_from_mttf(1000.0).unwrap();
        assert!((q / 1.389e-8 - 1.0).abs() < 1e-3);
    }
}
