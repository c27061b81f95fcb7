//! Robust accommodation of failed sensors (seed 003 Appendix B, eqs.
//! (B-3)-(B-6)): a relation written as an ARMA model of sensor i,
//! y_i(k) = Σ_{j=1}^{p} ω_j y_i(k−j) + Σ_{l≠i} Σ_{j=0}^{p} μ_{lj} y_l(k−j) +
//! Σ_c Σ_{j=0}^{p} ν_{cj} u_c(k−j) (with the input terms the report says
//! "can be included"), drives a closed-loop
//! estimate in normal operation and an open-loop one once sensor i is
//! declared failed.  The relation comes from a parity check (A-2-63), a
//! robust MISO ARMA model (Table 5-8) or a row of the robust AR predictor
//! (B-9)-(B-18).  [`AccommodationBank`] holds one estimator per sensor and
//! feeds the open-loop estimates of the failed sensors to the others.

use crate::error::{DetectError, invalid, require_len};
use fdcert_linsys::faer::Mat;
use fdcert_linsys::{invert_checked, spectral_radius};
use fdcert_parity::{ArPredictor, ArmaModel, ParityCheck};
use std::collections::VecDeque;

/// Leading coefficients below this magnitude do not define a relation for y_i(k).
const LEAD_TOL: f64 = 1e-12;

/// The estimator of one sensor from one relation over outputs and controls.
#[derive(Debug, Clone)]
pub struct SensorEstimator {
    sensor: usize,
    /// ω_1 … ω_p.
    omega: Vec<f64>,
    /// μ_{lj} for j = 0 … p over every output (zero at `sensor`).
    mu: Vec<Vec<f64>>,
    /// ν_{cj} for j = 0 … p over every control.
    nu: Vec<Vec<f64>>,
    blend: f64,
    failed: bool,
    /// ŷ_i(k−1), …, ŷ_i(k−p).
    own: VecDeque<f64>,
    /// The outputs as used at k−1, …, k−p (failed sensors replaced by their estimates).
    outputs: VecDeque<Vec<f64>>,
    /// u(k−1), …, u(k−p).
    controls: VecDeque<Vec<f64>>,
}

impl SensorEstimator {
    /// From a parity check of order p over NO outputs and NC controls
    /// (A-2-63): ω_j = −g_{(p−j)i}/g_{pi}, μ_{lj} = −g_{(p−j)l}/g_{pi} and
    /// ν_{cj} = −h_{(p−j)c}/g_{pi} for the control coefficients h; K ∈ [0, 1]
    /// is the closed-loop blending gain of eq. (B-4) (unspecified in the report).
    ///
    /// # Errors
    /// Coefficients that do not fill the window, a bad sensor index, a zero
    /// coefficient of y_i(k) (the relation does not determine y_i(k)), or K
    /// outside [0, 1].
    ///
    /// [ref: seed003 eqs. (B-3)-(B-4)]
    pub fn new(check: &ParityCheck, sensor: usize, blend: f64) -> Result<Self, DetectError> {
        let w = &check.window;
        require_len("parity check coefficients (the window's length)", w.len(), check.coefficients.len())?;
        if sensor >= w.outputs {
            return Err(DetectError::Dimension { what: "sensor index (0-based)", expected: w.outputs, found: sensor });
        }
        let p = w.order;
        let g = |age: usize, l: usize| check.coefficients[w.output_index(age, l)];
        let h = |age: usize, c: usize| check.coefficients[w.control_index(age, c)];
        let lead = lead_coefficient(g(p, sensor))?;
        // Sample k − j is age p − j from the oldest.
        let omega = (1..=p).map(|j| -g(p - j, sensor) / lead).collect();
        let mu = (0..=p)
            .map(|j| (0..w.outputs).map(|l| if l == sensor { 0.0 } else { -g(p - j, l) / lead }).collect())
            .collect();
        let nu = (0..=p).map(|j| (0..w.controls).map(|c| -h(p - j, c) / lead).collect()).collect();
        Self::from_relation(sensor, omega, mu, nu, blend)
    }

    /// From the robust MISO ARMA model of one sensor (Table 5-8), a relation
    /// of y_i with its own past and the controls only, in a system of
    /// `outputs` sensors: ω_j = −a_{p−j}/a_p, ν_{cj} = −b_{(p−j)c}/a_p, no
    /// other sensor enters.
    ///
    /// # Errors
    /// A sensor index not below `outputs`, a zero y_i(k) coefficient, K outside [0, 1].
    ///
    /// [ref: seed003 Table 5-8; seed003 eq. (B-3)]
    pub fn from_arma(model: &ArmaModel, outputs: usize, blend: f64) -> Result<Self, DetectError> {
        let (sensor, p) = (model.sensor, model.ar.len().saturating_sub(1));
        if sensor >= outputs {
            return Err(DetectError::Dimension {
                what: "ARMA model's sensor (0-based)",
                expected: outputs,
                found: sensor,
            });
        }
        require_len("ARMA MA rows (p + 1)", p + 1, model.ma.nrows())?;
        let lead = lead_coefficient(model.ar[p])?;
        let omega = (1..=p).map(|j| -model.ar[p - j] / lead).collect();
        let mu = vec![vec![0.0; outputs]; p + 1];
        let nu = (0..=p).map(|j| (0..model.ma.ncols()).map(|c| -model.ma[(p - j, c)] / lead).collect()).collect();
        Self::from_relation(sensor, omega, mu, nu, blend)
    }

    /// From row i of the robust AR predictor ŷ(k) = Σ_{j=1}^{p} φ_j y(k−j)
    /// (eq. (B-9)): ω_j = (φ_j)_{ii}, μ_{lj} = (φ_j)_{il} for j ≥ 1, μ_{l0} = 0;
    /// no controls (the predictor's model has none, eq. (B-7)).
    ///
    /// # Errors
    /// A bad sensor index, Φ not m × p·m, K outside [0, 1].
    ///
    /// [ref: seed003 eq. (B-9)]
    pub fn from_ar_predictor(predictor: &ArPredictor, sensor: usize, blend: f64) -> Result<Self, DetectError> {
        let phi = &predictor.phi;
        let m = phi.nrows();
        if sensor >= m {
            return Err(DetectError::Dimension { what: "sensor index (0-based)", expected: m, found: sensor });
        }
        if m == 0 || phi.ncols() % m != 0 || phi.ncols() == 0 {
            return Err(DetectError::Dimension {
                what: "AR predictor Φ columns (p · m)",
                expected: m,
                found: phi.ncols(),
            });
        }
        let p = phi.ncols() / m;
        let at = |j: usize, l: usize| phi[(sensor, (j - 1) * m + l)];
        let omega = (1..=p).map(|j| at(j, sensor)).collect();
        let mu =
            (0..=p).map(|j| (0..m).map(|l| if j == 0 || l == sensor { 0.0 } else { at(j, l) }).collect()).collect();
        Self::from_relation(sensor, omega, mu, vec![Vec::new(); p + 1], blend)
    }

    fn from_relation(
        sensor: usize,
        omega: Vec<f64>,
        mu: Vec<Vec<f64>>,
        nu: Vec<Vec<f64>>,
        blend: f64,
    ) -> Result<Self, DetectError> {
        if !(0.0..=1.0).contains(&blend) {
            return Err(invalid("blending gain K", blend, "in [0, 1]"));
        }
        if let Some(&bad) = omega.iter().chain(mu.iter().flatten()).chain(nu.iter().flatten()).find(|v| !v.is_finite())
        {
            return Err(invalid("relation coefficient", bad, "finite"));
        }
        let p = omega.len();
        let (outputs, controls) = (mu[0].len(), nu[0].len());
        Ok(SensorEstimator {
            sensor,
            omega,
            mu,
            nu,
            blend,
            failed: false,
            own: VecDeque::from(vec![0.0; p]),
            outputs: VecDeque::from(vec![vec![0.0; outputs]; p]),
            controls: VecDeque::from(vec![vec![0.0; controls]; p]),
        })
    }

    /// The sensor this estimator estimates (0-based).
    ///
    /// [ref: support]
    pub fn sensor(&self) -> usize {
        self.sensor
    }

    /// Declares the sensor failed: from now on the estimate is open loop (eq. (B-6)).
    ///
    /// [ref: seed003 eq. (B-6)]
    pub fn declare_failed(&mut self) {
        self.failed = true;
    }

    /// Whether the sensor has been declared failed.
    ///
    /// [ref: support]
    pub fn is_failed(&self) -> bool {
        self.failed
    }

    /// The spectral radius of the open-loop recursion of eq. (B-6),
    /// ŷ_i(k) = Σ ω_j ŷ_i(k−j) + (terms in the other signals): the largest
    /// |z| with z^p = Σ_j ω_j z^{p−j} (the companion matrix of ω; 0 for
    /// p = 0).  At 1 or above the open-loop estimate's error grows once the
    /// sensor is declared failed; the report does not discuss this, and a
    /// relation chosen for robustness alone (Table 5-8's MISO ARMA models,
    /// say) need not be stable.
    ///
    /// # Errors
    /// A failed eigenvalue iteration.
    ///
    /// [ref: beyond]
    pub fn open_loop_spectral_radius(&self) -> Result<f64, DetectError> {
        let p = self.omega.len();
        let companion = Mat::from_fn(p, p, |r, c| {
            if r == 0 {
                self.omega[c]
            } else if r == c + 1 {
                1.0
            } else {
                0.0
            }
        });
        Ok(spectral_radius("open-loop estimator's AR part", companion.as_ref())?)
    }

    /// Feeds y(k) (all sensors; y_i is ignored once failed) and u(k), and
    /// returns ŷ_i(k): ȳ_i(k) = Σ ω_j ŷ_i(k−j) + Σ_{l≠i} Σ_j μ_lj y_l(k−j) +
    /// Σ_c Σ_j ν_cj u_c(k−j) (eq. (B-5)), then ŷ_i = ȳ_i + K (y_i − ȳ_i) in
    /// normal operation (eq. (B-4)), ŷ_i = ȳ_i once failed (eq. (B-6)).
    /// Samples before the first are zero (the plant at its base point).
    ///
    /// # Errors
    /// `y` or `u` of the wrong length, or a non-finite entry.
    ///
    /// [ref: seed003 eqs. (B-4)-(B-6)]
    pub fn step(&mut self, y: &[f64], u: &[f64]) -> Result<f64, DetectError> {
        self.check_sample(y, u)?;
        let predicted = self.prediction(y, u);
        let estimate = self.blended(predicted, y[self.sensor]);
        self.record(y, u, estimate);
        Ok(estimate)
    }

    fn check_sample(&self, y: &[f64], u: &[f64]) -> Result<(), DetectError> {
        require_len("output vector", self.mu[0].len(), y.len())?;
        require_len("control vector", self.nu[0].len(), u.len())?;
        match y.iter().chain(u).find(|v| !v.is_finite()) {
            Some(&bad) => Err(invalid("sample entry", bad, "finite")),
            None => Ok(()),
        }
    }

    /// ȳ_i(k) of eq. (B-5) from the current y(k), u(k) and the stored past.
    fn prediction(&self, y: &[f64], u: &[f64]) -> f64 {
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, z)| x * z).sum::<f64>();
        let ar: f64 = self.omega.iter().zip(&self.own).map(|(w, v)| w * v).sum();
        let now = dot(&self.mu[0], y) + dot(&self.nu[0], u);
        let past: f64 = (1..=self.omega.len())
            .map(|j| dot(&self.mu[j], &self.outputs[j - 1]) + dot(&self.nu[j], &self.controls[j - 1]))
            .sum();
        ar + now + past
    }

    fn blended(&self, predicted: f64, measured: f64) -> f64 {
        if self.failed { predicted } else { predicted + self.blend * (measured - predicted) }
    }

    fn record(&mut self, y: &[f64], u: &[f64], estimate: f64) {
        if !self.omega.is_empty() {
            self.own.push_front(estimate);
            self.own.truncate(self.omega.len());
            self.outputs.push_front(y.to_vec());
            self.outputs.truncate(self.omega.len());
            self.controls.push_front(u.to_vec());
            self.controls.truncate(self.omega.len());
        }
    }
}

fn lead_coefficient(lead: f64) -> Result<f64, DetectError> {
    if lead.is_finite() && lead.abs() >= LEAD_TOL {
        Ok(lead)
    } else {
        Err(invalid("coefficient of y_i(k)", lead, "finite and non-zero"))
    }
}

/// One estimator per sensor (Appendix B): every sensor is estimated in
/// closed loop until it is declared failed, then in open loop; the
/// estimates of the failed sensors replace their measurements in every
/// other estimator ("use the open loop estimate for y_1 in computing ŷ_ℓ").
#[derive(Debug, Clone)]
pub struct AccommodationBank {
    estimators: Vec<SensorEstimator>,
}

impl AccommodationBank {
    /// A bank whose estimator i estimates sensor i.
    ///
    /// # Errors
    /// No estimators, an estimator for another sensor than its place, or
    /// estimators over different numbers of outputs or controls.
    ///
    /// [ref: seed003 eqs. (B-4)-(B-6)]
    pub fn new(estimators: Vec<SensorEstimator>) -> Result<Self, DetectError> {
        let first = estimators.first().ok_or(DetectError::Dimension {
            what: "accommodation bank estimators (one per sensor)",
            expected: 1,
            found: 0,
        })?;
        let (outputs, controls) = (first.mu[0].len(), first.nu[0].len());
        require_len("accommodation bank estimators (one per sensor)", outputs, estimators.len())?;
        for (i, e) in estimators.iter().enumerate() {
            require_len("estimator's sensor (estimator i estimates sensor i)", i, e.sensor)?;
            require_len("estimator's outputs", outputs, e.mu[0].len())?;
            require_len("estimator's controls", controls, e.nu[0].len())?;
        }
        Ok(AccommodationBank { estimators })
    }

    /// Declares `sensor` (0-based) failed; declaring it again changes nothing.
    ///
    /// # Errors
    /// A sensor index outside the bank.
    ///
    /// [ref: seed003 eq. (B-6)]
    pub fn declare_failed(&mut self, sensor: usize) -> Result<(), DetectError> {
        let n = self.estimators.len();
        let e = self.estimators.get_mut(sensor).ok_or(DetectError::Dimension {
            what: "failed sensor (0-based)",
            expected: n,
            found: sensor,
        })?;
        e.declare_failed();
        Ok(())
    }

    /// The estimators, estimator i for sensor i.
    ///
    /// [ref: support]
    pub fn estimators(&self) -> &[SensorEstimator] {
        &self.estimators
    }

    /// The sensors declared failed, in increasing order.
    ///
    /// [ref: support]
    pub fn failed(&self) -> Vec<usize> {
        self.estimators.iter().filter(|e| e.failed).map(|e| e.sensor).collect()
    }

    /// Feeds y(k) and u(k) and returns ŷ(k) for every sensor.  The failed
    /// sensors' open-loop estimates (B-6) depend on each other through
    /// their current-sample weights μ_{g0}; they solve (I − M) ŷ_F = c, with
    /// c the estimates from the healthy sensors and the past, and then stand
    /// in for the failed measurements in the healthy sensors' closed-loop
    /// estimates (B-4)-(B-5).
    ///
    /// # Errors
    /// `y` or `u` of the wrong length or not finite; a coupling I − M of
    /// reciprocal condition at most 1e-13 (the failed sensors' relations do
    /// not determine them: [`fdcert_linsys::LinsysError::IllPosed`]).
    ///
    /// [ref: seed003 eqs. (B-4)-(B-6)]
    pub fn step(&mut self, y: &[f64], u: &[f64]) -> Result<Vec<f64>, DetectError> {
        self.estimators[0].check_sample(y, u)?;
        let failed = self.failed();
        let mut used = y.to_vec();
        for &f in &failed {
            used[f] = 0.0;
        }
        if !failed.is_empty() {
            let c: Vec<f64> = failed.iter().map(|&f| self.estimators[f].prediction(&used, u)).collect();
            let coupling = Mat::from_fn(failed.len(), failed.len(), |a, b| {
                let identity = if a == b { 1.0 } else { 0.0 };
                identity - self.estimators[failed[a]].mu[0][failed[b]]
            });
            let inverse = invert_checked(
                "the failed sensors' open-loop estimates",
                "M (their current-sample weights on each other)",
                coupling.as_ref(),
            )?;
            for (a, &f) in failed.iter().enumerate() {
                used[f] = (0..failed.len()).map(|b| inverse[(a, b)] * c[b]).sum();
            }
        }
        let estimates: Vec<f64> = self
            .estimators
            .iter()
            .map(|e| if e.failed { used[e.sensor] } else { e.blended(e.prediction(&used, u), y[e.sensor]) })
            .collect();
        for (e, &v) in self.estimators.iter_mut().zip(&estimates) {
            e.record(&used, u, v);
        }
        Ok(estimates)
    }
}
