//! The fault signal a failure adds to a system's fault inputs.

/// λ(s), the fault signal on a system's fault inputs s steps (frames)
/// after the failure, zero before: it "switches on" at the failure time
/// (Wheeler et al. eq. (14); Hu & Seiler 2015's bias f from the failure
/// frame on).  The one definition the fault chains and the certification
/// share.
#[derive(Debug, Clone, PartialEq)]
pub enum FaultSignal {
    /// A constant bias b on the fault inputs: λ(s) = b for s >= 0.
    Bias(Vec<f64>),
    /// A ramp: λ(s) = slope·(s + 1) for s >= 0 (slope per step).
    Ramp(Vec<f64>),
    /// Any signal: λ(s) = values\[s\] for s < values.len(), then the last value held.
    Samples(Vec<Vec<f64>>),
}

impl FaultSignal {
    /// Number of fault inputs it drives.
    ///
    /// [ref: support]
    pub fn dim(&self) -> usize {
        match self {
            FaultSignal::Bias(b) | FaultSignal::Ramp(b) => b.len(),
            FaultSignal::Samples(v) => v.first().map_or(0, Vec::len),
        }
    }

    /// λ(s) written into `out` (length [`FaultSignal::dim`]).
    ///
    /// [ref: seed000 eq. (14)]
    pub fn value_into(&self, s: usize, out: &mut [f64]) {
        for (j, o) in out.iter_mut().enumerate() {
            *o = self.component(s, j);
        }
    }

    /// λ_j(s), input `j` (below [`FaultSignal::dim`]) of λ(s).
    ///
    /// ```
    /// use fdcert_linsys::FaultSignal;
    /// assert_eq!(FaultSignal::Ramp(vec![0.5]).component(3, 0), 2.0);
    /// assert_eq!(FaultSignal::Samples(vec![vec![1.0], vec![4.0]]).component(9, 0), 4.0);
    /// ```
    ///
    /// [ref: seed000 eq. (14)]
    pub fn component(&self, s: usize, j: usize) -> f64 {
        match self {
            FaultSignal::Bias(b) => b[j],
            FaultSignal::Ramp(m) => m[j] * (s + 1) as f64,
            FaultSignal::Samples(v) => v[s.min(v.len() - 1)][j],
        }
    }

    /// The first number that is not finite among its parameters (biases, slopes or samples).
    ///
    /// ```
    /// use fdcert_linsys::FaultSignal;
    /// assert_eq!(FaultSignal::Bias(vec![1.0, 2.0]).first_non_finite(), None);
    /// assert_eq!(FaultSignal::Samples(vec![vec![1.0], vec![f64::INFINITY]]).first_non_finite(), Some(f64::INFINITY));
    /// ```
    ///
    /// [ref: support]
    pub fn first_non_finite(&self) -> Option<f64> {
        match self {
            FaultSignal::Bias(v) | FaultSignal::Ramp(v) => v.iter().copied().find(|x| !x.is_finite()),
            FaultSignal::Samples(v) => v.iter().flatten().copied().find(|x| !x.is_finite()),
        }
    }

    /// True when λ(s) does not depend on s (what lets responses share a state).
    ///
    /// [ref: support]
    pub fn is_constant(&self) -> bool {
        match self {
            FaultSignal::Bias(_) => true,
            FaultSignal::Ramp(m) => m.iter().all(|&v| v == 0.0),
            FaultSignal::Samples(v) => v.windows(2).all(|w| w[0] == w[1]),
        }
    }
}
