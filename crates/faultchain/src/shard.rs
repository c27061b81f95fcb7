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
/// step's chunks it computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    index: usize,
    count: usize,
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

/// The analysis from all its shards (in any order): every step's chunks
/// added in chunk order, exactly as the unsharded run adds them.
///
/// # Errors
/// No parts; parts of different analyses (steps, thresholds, algorithm,
/// moments or shard counts differ); a shard missing or given twice; chunk
/// ranges that do not tile a step.
///
/// [ref: beyond]
pub fn merge(parts: &[PartialAnalysis]) -> Result<Analysis, FaultChainError> {
    let first = parts.first().ok_or_else(|| FaultChainError::Shards("none given".into()))?;
    let count = first.shard.count;
    let mut by_index: Vec<Option<&PartialAnalysis>> = vec![None; count];
    for p in parts {
        if p.shard.count != count {
            return Err(mismatch("shard counts"));
        }
        if p.algorithm != first.algorithm {
            return Err(mismatch("algorithms"));
        }
        if p.k != first.k || p.steps.len() != first.k.len() {
            return Err(mismatch("steps"));
        }
        if p.thresholds != first.thresholds {
            return Err(mismatch("thresholds"));
        }
        // Bit comparison: the shards must have run the same model.
        let same =
            |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        if !same(&p.mean, &first.mean) || !same(&p.std, &first.std) || !same(&p.p_h1, &first.p_h1) {
            return Err(mismatch("fault-free moments"));
        }
        let slot = &mut by_index[p.shard.index];
        if slot.is_some() {
            return Err(FaultChainError::Shards(format!("shard {}/{count} is given twice", p.shard.index)));
        }
        *slot = Some(p);
    }
    let ordered: Vec<&PartialAnalysis> = by_index
        .iter()
        .enumerate()
        .map(|(i, s)| s.ok_or_else(|| FaultChainError::Shards(format!("shard {i}/{count} is missing"))))
        .collect::<Result<_, _>>()?;
    let n_thr = first.thresholds.len();
    let mut out: Vec<Vec<StepMetrics>> = Vec::with_capacity(first.k.len());
    for (s, &k) in first.k.iter().enumerate() {
        let steps: Vec<&PartialStep> = ordered.iter().map(|p| &p.steps[s]).collect();
        let mut next = 0;
        for st in &steps {
            if st.first_chunk != next || st.total_chunks != steps[0].total_chunks {
                return Err(mismatch("chunk ranges"));
            }
            next += st.chunks.len();
        }
        if next != steps[0].total_chunks || steps.iter().any(|st| st.chunks.iter().any(|c| c.len() != n_thr)) {
            return Err(mismatch("chunk ranges"));
        }
        let base = steps.iter().find_map(|st| st.base.as_deref());
        let chunks = steps.iter().flat_map(|st| st.chunks.iter().map(Vec::as_slice));
        let failed = StepParts::total(base, chunks, n_thr);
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
