//! The two-level FDI structure of seed 003 Sec. 5.1.3 (Fig. 5-2): WSSR
//! triggers on fast, low-order residuals; a trigger starts the verify SPRTs
//! (each sensor failure against no failure) and the isolate SPRTs (every pair
//! of sensor failures); a failure is identified when every SPRT involving it
//! votes for it, and the alarm is cleared when every verify SPRT accepts no
//! failure.  Between the two, the hypotheses not yet excluded form the
//! ambiguity set.
//!
//! By default the SPRTs start at the trigger sample.  With
//! [`TwoLevel::with_lookback`] they start L samples earlier: at the trigger
//! they first run over the L residual vectors before it (kept in a ring),
//! so a failure that began within the trigger's monitoring window counts
//! from its start (Sec. 5.1.3: the second-level tests may begin "at the
//! initial point in the monitoring data window").

use crate::error::DetectError;
use crate::sprt::{Sprt, SprtOutcome};
use crate::wssr::WssrTrigger;
use std::collections::VecDeque;

/// A hypothesis: 0 = no failure, i >= 1 = a bias of sensor i.
pub type Hypothesis = usize;

/// One SPRT of the second level: `first` against `second`.
#[derive(Debug, Clone)]
pub struct PairTest {
    /// The hypothesis favoured by s > t⁺.
    pub first: Hypothesis,
    /// The hypothesis favoured by s < t⁻.
    pub second: Hypothesis,
    /// The test.
    pub sprt: Sprt,
}

/// Something the logic decided at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FdiEvent {
    /// A WSSR trigger (index) fired: the SPRTs start.
    Triggered { step: usize, trigger: usize },
    /// Every verify SPRT accepted no failure: back to monitoring.
    Cleared { step: usize },
    /// Every SPRT involving this sensor voted for it.
    Isolated { step: usize, sensor: Hypothesis },
}

#[derive(Debug, Clone, PartialEq)]
enum Phase {
    Monitoring,
    Testing,
    Isolated(Hypothesis),
}

/// The two-level logic.
#[derive(Debug, Clone)]
pub struct TwoLevel {
    triggers: Vec<WssrTrigger>,
    tests: Vec<PairTest>,
    votes: Vec<Option<Hypothesis>>,
    sensors: usize,
    phase: Phase,
    step: usize,
    lookback: usize,
    history: VecDeque<Vec<f64>>,
}

impl TwoLevel {
    /// Triggers and second-level tests over hypotheses 0..=sensors.
    ///
    /// # Errors
    /// No trigger, or a test naming a hypothesis beyond `sensors` or the same one twice.
    ///
    /// [ref: seed003 Sec. 5.1.3; seed003 Fig. 5-2]
    pub fn new(triggers: Vec<WssrTrigger>, tests: Vec<PairTest>, sensors: usize) -> Result<Self, DetectError> {
        if triggers.is_empty() {
            return Err(DetectError::Dimension { what: "WSSR triggers", expected: 1, found: 0 });
        }
        for t in &tests {
            if t.first > sensors || t.second > sensors || t.first == t.second {
                return Err(crate::error::invalid(
                    "SPRT hypothesis",
                    t.first.max(t.second) as f64,
                    "distinct and <= the sensor count",
                ));
            }
        }
        let votes = vec![None; tests.len()];
        Ok(TwoLevel {
            triggers,
            tests,
            votes,
            sensors,
            phase: Phase::Monitoring,
            step: 0,
            lookback: 0,
            history: VecDeque::new(),
        })
    }

    /// The same logic whose SPRTs, at a trigger, start `samples` samples
    /// before it (0: at the trigger sample, the default); fewer at the start
    /// of the run, when fewer samples exist.  The history grows with the
    /// samples seen (up to `samples`), so any count is accepted.
    ///
    /// [ref: seed003 Sec. 5.1.3]
    pub fn with_lookback(self, samples: usize) -> Self {
        TwoLevel { lookback: samples, history: VecDeque::new(), ..self }
    }

    /// Votes of the untriggered tests on one residual vector.
    fn vote(&mut self, v: &[f64]) -> Result<(), DetectError> {
        for (t, vote) in self.tests.iter_mut().zip(self.votes.iter_mut()) {
            if vote.is_some() {
                continue;
            }
            match t.sprt.step(v)? {
                SprtOutcome::AcceptFirst => *vote = Some(t.first),
                SprtOutcome::AcceptSecond => *vote = Some(t.second),
                SprtOutcome::Continue => {}
            }
        }
        Ok(())
    }

    /// Keeps the last `lookback` residual vectors.
    fn remember(&mut self, v: &[f64]) {
        if self.lookback == 0 {
            return;
        }
        if self.history.len() == self.lookback {
            self.history.pop_front();
        }
        self.history.push_back(v.to_vec());
    }

    /// The hypotheses no SPRT has voted against (all of them while monitoring).
    ///
    /// [ref: seed003 Sec. 5.1.3]
    pub fn ambiguity_set(&self) -> Vec<Hypothesis> {
        (0..=self.sensors)
            .filter(|&h| {
                self.tests.iter().zip(&self.votes).all(|(t, v)| match v {
                    Some(winner) => !((t.first == h || t.second == h) && *winner != h),
                    None => true,
                })
            })
            .collect()
    }

    /// The hypothesis each second-level test has voted for (None: undecided), in test order.
    ///
    /// [ref: support]
    pub fn votes(&self) -> &[Option<Hypothesis>] {
        &self.votes
    }

    /// The SPRT statistics (for plotting), in test order.
    ///
    /// [ref: support]
    pub fn sprt_statistics(&self) -> Vec<f64> {
        self.tests.iter().map(|t| t.sprt.statistic()).collect()
    }

    /// The WSSR statistics, in trigger order.
    ///
    /// [ref: support]
    pub fn trigger_statistics(&self) -> Vec<f64> {
        self.triggers.iter().map(WssrTrigger::statistic).collect()
    }

    /// Feeds the residual vector of one sample.
    ///
    /// # Errors
    /// A residual index beyond `v`.
    ///
    /// [ref: seed003 Sec. 5.1.3]
    pub fn step(&mut self, v: &[f64]) -> Result<Vec<FdiEvent>, DetectError> {
        let events = self.decide(v);
        self.remember(v);
        events
    }

    fn decide(&mut self, v: &[f64]) -> Result<Vec<FdiEvent>, DetectError> {
        let step = self.step;
        self.step += 1;
        let mut events = Vec::new();
        let mut fired = None;
        for (i, trig) in self.triggers.iter_mut().enumerate() {
            if trig.step(v)? && fired.is_none() {
                fired = Some(i);
            }
        }
        match self.phase {
            Phase::Isolated(_) => return Ok(events),
            Phase::Monitoring => {
                let Some(trigger) = fired else { return Ok(events) };
                events.push(FdiEvent::Triggered { step, trigger });
                self.phase = Phase::Testing;
                for t in &mut self.tests {
                    t.sprt.reset();
                }
                self.votes.iter_mut().for_each(|v| *v = None);
                for past in std::mem::take(&mut self.history) {
                    self.vote(&past)?;
                    self.history.push_back(past);
                }
            }
            Phase::Testing => {}
        }
        self.vote(v)?;
        // Cleared: every verify test (one side 0) voted 0.
        let verify: Vec<&Option<Hypothesis>> =
            self.tests.iter().zip(&self.votes).filter(|(t, _)| t.first == 0 || t.second == 0).map(|(_, v)| v).collect();
        if !verify.is_empty() && verify.iter().all(|v| **v == Some(0)) {
            events.push(FdiEvent::Cleared { step });
            self.phase = Phase::Monitoring;
            self.triggers.iter_mut().for_each(WssrTrigger::reset);
            return Ok(events);
        }
        for sensor in 1..=self.sensors {
            let involved: Vec<&Option<Hypothesis>> = self
                .tests
                .iter()
                .zip(&self.votes)
                .filter(|(t, _)| t.first == sensor || t.second == sensor)
                .map(|(_, v)| v)
                .collect();
            if !involved.is_empty() && involved.iter().all(|v| **v == Some(sensor)) {
                events.push(FdiEvent::Isolated { step, sensor });
                self.phase = Phase::Isolated(sensor);
                break;
            }
        }
        Ok(events)
    }
}

/// The structure of Sec. 5.1.4 for one detection check per sensor (check j
/// most sensitive to sensor j, as Table 5-1): WSSR trigger j on residual j;
/// verify SPRT j (bias of sensor j against no failure) on residual j; isolate
/// SPRT (i, j), i > j, on residuals {i, j} (bias of sensor i against bias of
/// sensor j, as the s_21 … s_51 of Fig. 5-6).  Signatures are the residual
/// means b_j c_ij; covariances are sub-blocks of `covariance` (the residual
/// covariance W · ACF · Wᵀ), the isolate tests' in full or diagonal.
#[derive(Debug, Clone)]
pub struct SensorChecks<'a> {
    /// c_ij = w_iᵀ b_j: row i = check i, column j = sensor j.
    pub sensitivities: &'a [Vec<f64>],
    /// The residual covariance (checks × checks).
    pub covariance: fdcert_linsys::faer::MatRef<'a, f64>,
    /// Design bias size of each sensor.
    pub bias_sizes: &'a [f64],
    /// WSSR α.
    pub alpha: f64,
    /// WSSR threshold (the same for every trigger).
    pub wssr_threshold: f64,
    /// SPRT thresholds (t⁺, t⁻).
    pub sprt_thresholds: (f64, f64),
    /// Treat the two residuals of an isolate test as uncorrelated (SP_COV
    /// diagonal).  SIMULATE's SP_COV of the isolate tests is not printed
    /// (Fig. C-7 elides it); only this reading reproduces the text's "the most
    /// difficult decision is between sensor 1 and 5" (cargo xtask reproduce
    /// seed003-figs5-3-to-5-7).
    pub diagonal_isolation: bool,
}

impl TwoLevel {
    /// See [`SensorChecks`].
    ///
    /// # Errors
    /// Sizes that disagree, or a covariance that is not positive definite.
    ///
    /// [ref: seed003 Sec. 5.1.3]
    pub fn for_sensor_checks(s: &SensorChecks<'_>) -> Result<Self, DetectError> {
        let n = s.sensitivities.len();
        crate::error::require_len("bias sizes (one per sensor)", n, s.bias_sizes.len())?;
        crate::error::require_len("residual covariance rows", n, s.covariance.nrows())?;
        crate::error::require_len("residual covariance columns", n, s.covariance.ncols())?;
        for row in s.sensitivities {
            crate::error::require_len("sensitivities per check (one per sensor)", n, row.len())?;
        }
        let sub = |idx: &[usize]| {
            fdcert_linsys::faer::Mat::from_fn(idx.len(), idx.len(), |a, b| {
                if a == b || !s.diagonal_isolation { s.covariance[(idx[a], idx[b])] } else { 0.0 }
            })
        };
        // Mean of residuals idx under a bias of sensor j (0 = none).
        let signature = |idx: &[usize], sensor: usize| -> Vec<f64> {
            idx.iter()
                .map(|&i| if sensor == 0 { 0.0 } else { s.bias_sizes[sensor - 1] * s.sensitivities[i][sensor - 1] })
                .collect()
        };
        let mut triggers = Vec::with_capacity(n);
        let mut tests = Vec::new();
        for j in 0..n {
            triggers.push(WssrTrigger::new(vec![j], sub(&[j]).as_ref(), s.alpha, s.wssr_threshold)?);
            let sprt = Sprt::new(
                vec![j],
                &signature(&[j], j + 1),
                &signature(&[j], 0),
                sub(&[j]).as_ref(),
                s.sprt_thresholds,
            )?;
            tests.push(PairTest { first: j + 1, second: 0, sprt });
        }
        for i in 0..n {
            for j in 0..i {
                let idx = [i, j];
                let sprt = Sprt::new(
                    idx.to_vec(),
                    &signature(&idx, i + 1),
                    &signature(&idx, j + 1),
                    sub(&idx).as_ref(),
                    s.sprt_thresholds,
                )?;
                tests.push(PairTest { first: i + 1, second: j + 1, sprt });
            }
        }
        TwoLevel::new(triggers, tests, n)
    }

    /// The second-level tests as (first, second) hypothesis pairs, in order.
    ///
    /// [ref: support]
    pub fn test_pairs(&self) -> Vec<(Hypothesis, Hypothesis)> {
        self.tests.iter().map(|t| (t.first, t.second)).collect()
    }
}
