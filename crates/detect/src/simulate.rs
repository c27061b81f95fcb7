//! The SIMULATE program (seed 003 Appendix C.4, eqs. (C-23)-(C-26)): the
//! linear plant in deviations from its base point, driven by white or
//! first-order-Markov controls with sensor noise and bias failures, with the
//! parity residuals v_i(k) = w_iᵀ Z(k) and the residuals of a nominal Kalman
//! filter.  Seeded and deterministic.

use crate::error::{DetectError, invalid, require_len, require_positive};
use fdcert_linsys::StateSpace;
use fdcert_parity::{KalmanFilter, ParityCheck};
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};

/// How the controls δu are generated.
#[derive(Debug, Clone, PartialEq)]
pub enum InputModel {
    /// White: δu_i(k) = √q_i N(0, 1) (eqs. (C-1c), (C-24c)).
    White {
        /// Variances q_i.
        variances: Vec<f64>,
    },
    /// First-order Markov with stationary variances q_i and correlation time
    /// τ: δu(k+1) = a δu(k) + √(1 − a²) √q N(0, 1), a = exp(−Δt/τ) (Sec. 5.1.4:
    /// fuel flow, τ = 0.1 s, σ = 350 PPH).  Starts in the stationary law.
    Markov {
        /// Stationary variances q_i.
        variances: Vec<f64>,
        /// Correlation time, s.
        tau: f64,
    },
}

/// A sensor bias failure from `time` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasFailure {
    /// Onset, s (FAIL_TIME).
    pub time: f64,
    /// Sensor, 0-based (FAIL_SENSOR − 1).
    pub sensor: usize,
    /// Bias, scaled units (FAIL_BIAS).
    pub size: f64,
}

/// A SIMULATE run.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The truth model (nominal or perturbed: PERTURB_FLAG).
    pub truth: StateSpace,
    /// The controls.
    pub input: InputModel,
    /// Sensor-noise variances r_i (zeros for the noiseless runs of Fig. 5-3).
    pub sensor_noise: Vec<f64>,
    /// Bias failures.
    pub failures: Vec<BiasFailure>,
    /// TMAX, s; samples k = 0 .. ⌊TMAX/Δt⌋.
    pub duration: f64,
    /// SIM_SEED.
    pub seed: u64,
}

/// What a run produced, one entry per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// t_k = k Δt.
    pub time: Vec<f64>,
    /// δy(k) as measured: with sensor noise and bias failures.
    pub outputs: Vec<Vec<f64>>,
    /// δy(k) of the truth model alone, C δx + D δu: what the sensors would
    /// read without noise and failures (the reference of an accommodated estimate).
    pub true_outputs: Vec<Vec<f64>>,
    /// δu(k).
    pub controls: Vec<Vec<f64>>,
    /// v_i(k) of each parity check (eq. (C-26)); the window before k = 0 is at rest (zeros).
    pub parity: Vec<Vec<f64>>,
    /// Kalman-filter residuals (eq. (C-26a)), when a filter was given.
    pub kalman: Vec<Vec<f64>>,
}

/// Runs the simulation.  The Kalman filter is eq. (C-26) with C-26c read as
/// x̄(k) = A x̂(k−1) + B u(k−1) (the print's x̄(k−1) never uses the update).
///
/// # Errors
/// Variances of the wrong length or negative, checks over other signals than
/// the model's, a failure on a non-existent sensor, a non-positive duration or τ.
///
/// [ref: seed003 eqs. (C-23)-(C-26)]
pub fn simulate(sim: &Simulation, checks: &[ParityCheck], filter: Option<&KalmanFilter>) -> Result<Trace, DetectError> {
    let m = &sim.truth;
    let (n, nc, no, dt) = (m.n_states(), m.n_inputs(), m.n_outputs(), m.dt());
    require_positive("duration (TMAX)", sim.duration)?;
    require_len("sensor-noise variances", no, sim.sensor_noise.len())?;
    let (variances, a_markov) = match &sim.input {
        InputModel::White { variances } => (variances, 0.0),
        InputModel::Markov { variances, tau } => (variances, (-dt / require_positive("Markov τ", *tau)?).exp()),
    };
    require_len("control variances", nc, variances.len())?;
    for &v in variances.iter().chain(&sim.sensor_noise) {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(invalid("variance", v, "finite and >= 0"));
        }
    }
    for f in &sim.failures {
        if f.sensor >= no {
            return Err(DetectError::Dimension { what: "failure sensor (0-based)", expected: no, found: f.sensor });
        }
    }
    for c in checks {
        require_len("parity check outputs", no, c.window.outputs)?;
        require_len("parity check controls", nc, c.window.controls)?;
    }
    if let Some(kf) = filter {
        require_len("Kalman filter outputs", no, kf.nominal().n_outputs())?;
        require_len("Kalman filter states", n, kf.nominal().n_states())?;
    }
    let steps = (sim.duration / dt + 1e-9).floor() as usize;
    let max_order = checks.iter().map(|c| c.window.order).max().unwrap_or(0);
    let mut rng = ChaCha20Rng::seed_from_u64(sim.seed);
    let mut normal = move || -> f64 { StandardNormal.sample(&mut rng) };
    let sd_u: Vec<f64> = variances.iter().map(|v| v.sqrt()).collect();
    let sd_v: Vec<f64> = sim.sensor_noise.iter().map(|v| v.sqrt()).collect();
    let innovation = (1.0 - a_markov * a_markov).sqrt();
    let mut u: Vec<f64> = sd_u.iter().map(|s| s * normal()).collect();
    let mut x = vec![0.0; n];
    let (mut xhat, mut u_prev) = (vec![0.0; n], vec![0.0; nc]);
    let mut history_y: Vec<Vec<f64>> = vec![vec![0.0; no]; max_order];
    let mut history_u: Vec<Vec<f64>> = vec![vec![0.0; nc]; max_order];
    let mut trace = Trace {
        time: Vec::new(),
        outputs: Vec::new(),
        true_outputs: Vec::new(),
        controls: Vec::new(),
        parity: Vec::new(),
        kalman: Vec::new(),
    };
    let (a, b, c, d) = (m.a(), m.b(), m.c(), m.d());
    for k in 0..=steps {
        let t = k as f64 * dt;
        let truth: Vec<f64> = (0..no)
            .map(|i| (0..n).map(|j| c[(i, j)] * x[j]).sum::<f64>() + (0..nc).map(|j| d[(i, j)] * u[j]).sum::<f64>())
            .collect();
        let mut y: Vec<f64> = truth.iter().zip(&sd_v).map(|(y0, sd)| y0 + sd * normal()).collect();
        for f in &sim.failures {
            if t + 1e-12 >= f.time {
                y[f.sensor] += f.size;
            }
        }
        history_y.push(y.clone());
        history_u.push(u.clone());
        let first = history_y.len() - 1 - max_order;
        let parity = checks
            .iter()
            .map(|chk| {
                let w = &chk.window;
                let start = first + (max_order - w.order);
                let mut z = Vec::with_capacity(w.len());
                for age in 0..=w.order {
                    z.extend_from_slice(&history_y[start + age]);
                }
                for age in 0..=w.order {
                    z.extend_from_slice(&history_u[start + age]);
                }
                Ok(chk.residual(&z)?)
            })
            .collect::<Result<Vec<f64>, DetectError>>()?;
        if let Some(kf) = filter {
            let nom = kf.nominal();
            let (a0, b0, c0, d0, g) = (nom.a(), nom.b(), nom.c(), nom.d(), kf.gain());
            let xbar: Vec<f64> = (0..n)
                .map(|i| {
                    (0..n).map(|j| a0[(i, j)] * xhat[j]).sum::<f64>()
                        + (0..nc).map(|j| b0[(i, j)] * u_prev[j]).sum::<f64>()
                })
                .collect();
            let v: Vec<f64> = (0..no)
                .map(|i| {
                    y[i] - (0..n).map(|j| c0[(i, j)] * xbar[j]).sum::<f64>()
                        - (0..nc).map(|j| d0[(i, j)] * u[j]).sum::<f64>()
                })
                .collect();
            xhat = (0..n).map(|i| xbar[i] + (0..no).map(|j| g[(i, j)] * v[j]).sum::<f64>()).collect();
            trace.kalman.push(v);
        }
        trace.time.push(t);
        trace.outputs.push(y);
        trace.true_outputs.push(truth);
        trace.controls.push(u.clone());
        trace.parity.push(parity);
        if history_y.len() > max_order {
            history_y.remove(0);
            history_u.remove(0);
        }
        // δx(k+1) = A δx + B δu; the next control.
        x = (0..n)
            .map(|i| (0..n).map(|j| a[(i, j)] * x[j]).sum::<f64>() + (0..nc).map(|j| b[(i, j)] * u[j]).sum::<f64>())
            .collect();
        u_prev = u.clone();
        u = (0..nc).map(|i| a_markov * u[i] + innovation * sd_u[i] * normal()).collect();
    }
    Ok(trace)
}
