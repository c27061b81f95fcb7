//! An analysis cut into shards that run anywhere (other processes, other
//! machines) and merge into the very bits of the unsharded run.
//!
//! At each step the failed-tuple sum of seed 000 eqs. (5)-(6) runs over the
//! outermost component's options (healthy, or failed at τ = 1..=k) in fixed
//! chunks of 256; [`analyze`](crate::analyze) adds the chunks' partial sums in
//! chunk order.  Shard i of n computes a contiguous range of those chunks
//! ([`analyze_shard`]) and [`merge`] adds every shard's chunks in the same
//! order, so `merge(shards) == analyze(…)` bit for bit, whatever n and the
//! thread counts.  Each shard still runs the responses' recursion (O(ℓ·k)
//! per step), which is small beside the O(k^ℓ) sums it splits.

use crate::error::FaultChainError;
use crate::metrics::{
    Algorithm, Analysis, AnalysisOptions, Plan, StepMetrics, StepParts, fast, p_h1, series, step_metrics,
};
use crate::model::{Detector, FaultComponent, Threshold};
use fdcert_linsys::Dynamics;
use serde::{Deserialize, Serialize};

/// Shard `index` of `count` (0-based): which contiguous part of every
/// step's chunks it computes.  Read back through [`Shard::new`], so a
/// document cannot hold a shard that does not exist.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "ShardFields")]
pub struct Shard {
    index: usize,
    count: usize,
}

/// A [`Shard`] as a document holds it, before [`Shard::new`] checks it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ShardFields {
    index: usize,
    count: usize,
}

impl TryFrom<ShardFields> for Shard {
    type Error = FaultChainError;

    fn try_from(f: ShardFields) -> Result<Shard, FaultChainError> {
        Shard::new(f.index, f.count)
    }
}

impl Shard {
    /// The whole analysis as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// `count` = 0 or `index` >= `count`.
    ///
    /// [ref: support]
    pub fn new(index: usize, count: usize) -> Result<Shard, FaultChainError> {
        if count == 0 {
            return Err(FaultChainError::InvalidParameter { name: "shard count", value: 0.0, expected: "at least 1" });
        }
        if index >= count {
            return Err(FaultChainError::InvalidParameter {
                name: "shard index",
                value: index as f64,
                expected: "below the shard count (shards are numbered from 0)",
            });
        }
        Ok(Shard { index, count })
    }

    /// The shard's number, from 0.
    ///
    /// [ref: support]
    pub fn index(self) -> usize {
        self.index
    }

    /// How many shards there are.
    ///
    /// [ref: support]
    pub fn count(self) -> usize {
        self.count
    }

    /// This shard's chunks of `total`: [⌊i·total/n⌋, ⌊(i+1)·total/n⌋).
    pub(crate) fn range(self, total: usize) -> std::ops::Range<usize> {
        let at = |i: usize| (i as u128 * total as u128 / self.count as u128) as usize;
        at(self.index)..at(self.index + 1)
    }
}

/// One step of a shard: the fault-free side, which every shard computes
/// alike, and this shard's chunks of the failed-tuple sums.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartialStep {
    /// P(no component failed by k).
    healthy: f64,
    /// Terms outside the chunked sum, per threshold [TP, FN, bound] (bounded
    /// mode's directly summed combination; carried by shard 0 only).
    base: Option<Vec<[f64; 3]>>,
    /// The index of this shard's first chunk.
    first_chunk: usize,
    /// The step's number of chunks over all shards.
    total_chunks: usize,
    /// Per chunk, per threshold [TP, FN, bound].
    chunks: Vec<Vec<[f64; 3]>>,
}

/// What one shard of an analysis computed; [`merge`] turns every shard's
/// part into the [`Analysis`].  Serializable, so that shards can be written
/// where they ran and merged elsewhere (serde_json's `float_roundtrip`
/// keeps every bit).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartialAnalysis {
    shard: Shard,
    algorithm: Algorithm,
    k: Vec<usize>,
    mean: Vec<f64>,
    std: Vec<f64>,
    p_h1: Vec<f64>,
    thresholds: Vec<Threshold>,
    steps: Vec<PartialStep>,
}

impl PartialAnalysis {
    /// Which shard this is.
    ///
    /// [ref: support]
    pub fn shard(&self) -> Shard {
        self.shard
    }
}

/// Shard `shard` of [`analyze`](crate::analyze)'s sums: the same arguments,
/// and every step's chunks in the shard's range.
///
/// # Errors
/// As [`analyze`](crate::analyze), and the restricted and general-chain
/// oracles, which enumerate whole sequences and are not sharded.
///
/// [ref: beyond]
pub fn analyze_shard<D: Dynamics + Sync>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    at: &[usize],
    options: &AnalysisOptions<'_>,
    shard: Shard,
) -> Result<PartialAnalysis, FaultChainError> {
    let plan = Plan::new(det, comps, thresholds, at, options)?;
    if matches!(plan.algorithm, Algorithm::Restricted | Algorithm::GeneralChain) {
        return Err(FaultChainError::Unsupported(format!(
            "the {} oracle is not sharded (shard the superposition or shift sums)",
            plan.algorithm.name()
        )));
    }
    let mut steps = Vec::with_capacity(plan.steps.len());
    fast(det, comps, thresholds, &plan, options, shard, |free, parts| {
        steps.push(PartialStep {
            healthy: free.healthy,
            base: parts.base,
            first_chunk: parts.first_chunk,
            total_chunks: parts.total_chunks,
            chunks: parts.chunks,
        });
    })?;
    Ok(PartialAnalysis {
        shard,
        algorithm: plan.algorithm,
        mean: plan.steps.iter().map(|&k| plan.nom.mean[k]).collect(),
        std: plan.steps.iter().map(|&k| plan.nom.sd[k]).collect(),
        p_h1: plan.steps.iter().map(|&k| p_h1(comps, k)).collect(),
        k: plan.steps,
        thresholds: thresholds.to_vec(),
        steps,
    })
}

fn mismatch(what: &str) -> FaultChainError {
    FaultChainError::Shards(format!("their {what} differ"))
}

/// Part `part` of those given to [`merge`] is refused: `reason` names the field.
fn refuse(part: usize, reason: String) -> FaultChainError {
    FaultChainError::ShardPart { part, reason }
}

/// The probabilities a part carries are in [0, 1]; a sum of them may exceed
/// its exact value by the sums' rounding, at most this (seed 000's sums hold
/// a relative error below 1e-12).
const SUM_ROUNDING: f64 = 1e-12;

/// `Err` naming `field` unless `v` is in [0, 1].
fn probability(field: impl FnOnce() -> String, v: f64) -> Result<(), String> {
    if (0.0..=1.0).contains(&v) { Ok(()) } else { Err(format!("{} = {v}: must be a probability in [0, 1]", field())) }
}

impl PartialAnalysis {
    /// What one part must hold whatever the others: one entry per step in
    /// every series, valid thresholds, a finite fault-free mean, a positive
    /// deviation, probabilities in [0, 1] with P(no failure) + P(H_1) = 1,
    /// the directly summed terms in shard 0 only, one entry per threshold in
    /// every chunk, and chunk ranges inside the step's chunks.
    fn check(&self) -> Result<(), String> {
        let steps = self.k.len();
        for (name, len) in
            [("mean", self.mean.len()), ("std", self.std.len()), ("p_h1", self.p_h1.len()), ("steps", self.steps.len())]
        {
            if len != steps {
                return Err(format!("{name} has {len} entries for {steps} steps k"));
            }
        }
        for (j, t) in self.thresholds.iter().enumerate() {
            t.check().map_err(|e| format!("thresholds[{j}]: {e}"))?;
        }
        let n_thr = self.thresholds.len();
        for (s, st) in self.steps.iter().enumerate() {
            let (mean, sd, p_h1) = (self.mean[s], self.std[s], self.p_h1[s]);
            if !mean.is_finite() {
                return Err(format!("mean[{s}] = {mean}: must be finite"));
            }
            if !(sd > 0.0 && sd.is_finite()) {
                return Err(format!("std[{s}] = {sd}: must be positive and finite"));
            }
            probability(|| format!("p_h1[{s}]"), p_h1)?;
            probability(|| format!("steps[{s}].healthy"), st.healthy)?;
            if (st.healthy + p_h1 - 1.0).abs() > SUM_ROUNDING {
                return Err(format!(
                    "steps[{s}].healthy = {} with p_h1[{s}] = {p_h1}: P(no failure) + P(H_1) must be 1",
                    st.healthy
                ));
            }
            if st.base.is_some() && self.shard.index != 0 {
                return Err(format!("steps[{s}].base: only shard 0 carries the directly summed terms"));
            }
            let base = st.base.iter().map(|b| ("base".to_string(), b));
            let chunks = st.chunks.iter().enumerate().map(|(c, v)| (format!("chunks[{c}]"), v));
            for (name, terms) in base.chain(chunks) {
                if terms.len() != n_thr {
                    return Err(format!("steps[{s}].{name} has {} entries for {n_thr} thresholds", terms.len()));
                }
                for (j, term) in terms.iter().enumerate() {
                    for (i, &v) in term.iter().enumerate() {
                        probability(|| format!("steps[{s}].{name}[{j}][{i}]"), v)?;
                    }
                }
            }
            if st.first_chunk.checked_add(st.chunks.len()).is_none_or(|end| end > st.total_chunks) {
                return Err(format!(
                    "steps[{s}]: chunks {}..{}+{} outside the step's {} chunks",
                    st.first_chunk,
                    st.first_chunk,
                    st.chunks.len(),
                    st.total_chunks
                ));
            }
        }
        Ok(())
    }
}

/// The analysis from all its shards (in any order): every step's chunks
/// added in chunk order, exactly as the unsharded run adds them.  Nothing is
/// allocated by a count a part states: the parts are ordered among themselves.
///
/// # Errors
/// No parts; a part whose own values are out of range, or of another
/// analysis (steps, thresholds, algorithm, moments, P(no failure) or shard
/// counts differ): [`FaultChainError::ShardPart`] naming it and the field; a
/// shard missing or given twice; chunk ranges that do not tile a step;
/// merged sums P^TP + P^FN above P(H_1).
///
/// [ref: beyond]
pub fn merge(parts: &[PartialAnalysis]) -> Result<Analysis, FaultChainError> {
    let first = parts.first().ok_or_else(|| FaultChainError::Shards("none given".into()))?;
    let count = first.shard.count;
    // Bit comparison: the shards must have run the same model.
    let same = |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
    for (i, p) in parts.iter().enumerate() {
        p.check().map_err(|m| refuse(i, m))?;
        let differs = |what: &str| Err(refuse(i, format!("{what} differ from the first part's")));
        if p.shard.count != count {
            return Err(refuse(i, format!("shard.count = {}, the first part's is {count}", p.shard.count)));
        }
        if p.algorithm != first.algorithm {
            return differs("algorithm");
        }
        if p.k != first.k {
            return differs("steps k");
        }
        if p.thresholds != first.thresholds {
            return differs("thresholds");
        }
        if !same(&p.mean, &first.mean) || !same(&p.std, &first.std) || !same(&p.p_h1, &first.p_h1) {
            return differs("fault-free moments (mean, std, p_h1)");
        }
        if p.steps.iter().zip(&first.steps).any(|(a, b)| a.healthy.to_bits() != b.healthy.to_bits()) {
            return differs("steps[].healthy");
        }
    }
    let mut ordered: Vec<(usize, &PartialAnalysis)> = parts.iter().enumerate().collect();
    ordered.sort_by_key(|(_, p)| p.shard.index);
    for (i, &(at, p)) in ordered.iter().enumerate() {
        match p.shard.index.cmp(&i) {
            std::cmp::Ordering::Less => {
                return Err(refuse(at, format!("shard {}/{count} is given twice", p.shard.index)));
            }
            std::cmp::Ordering::Greater => {
                return Err(FaultChainError::Shards(format!("shard {i}/{count} is missing")));
            }
            std::cmp::Ordering::Equal => {}
        }
    }
    if ordered.len() < count {
        return Err(FaultChainError::Shards(format!("shard {}/{count} is missing", ordered.len())));
    }
    let n_thr = first.thresholds.len();
    let mut out: Vec<Vec<StepMetrics>> = Vec::with_capacity(first.k.len());
    for (s, &k) in first.k.iter().enumerate() {
        let steps: Vec<&PartialStep> = ordered.iter().map(|(_, p)| &p.steps[s]).collect();
        let mut next = 0;
        for st in &steps {
            if st.first_chunk != next || st.total_chunks != steps[0].total_chunks {
                return Err(mismatch("chunk ranges"));
            }
            next += st.chunks.len();
        }
        if next != steps[0].total_chunks {
            return Err(mismatch("chunk ranges"));
        }
        let base = steps.iter().find_map(|st| st.base.as_deref());
        let chunks = steps.iter().flat_map(|st| st.chunks.iter().map(Vec::as_slice));
        let failed = StepParts::total(base, chunks, n_thr);
        if let Some(j) = failed.iter().position(|&[tp, fn_, _]| tp + fn_ - first.p_h1[s] > SUM_ROUNDING) {
            let [tp, fn_, _] = failed[j];
            return Err(FaultChainError::Shards(format!(
                "at step k = {k}, threshold {j}: the chunks add up to P^TP + P^FN = {} above P(H_1) = {}",
                tp + fn_,
                first.p_h1[s]
            )));
        }
        let eps: Vec<f64> = first.thresholds.iter().map(|t| t.at(k)).collect();
        out.push(step_metrics(&eps, first.mean[s], first.std[s], steps[0].healthy, &failed, first.p_h1[s]));
    }
    Ok(Analysis {
        k: first.k.clone(),
        mean: first.mean.clone(),
        std: first.std.clone(),
        p_h1: first.p_h1.clone(),
        thresholds: series(&first.thresholds, &out),
        algorithm: first.algorithm,
    })
}
