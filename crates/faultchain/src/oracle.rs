//! The two brute-force rows of seed 000 Table I, kept as oracles for the
//! fast algorithms: the general Markov chain on the 2^ℓ binary-labelled
//! modes, every sequence θ_{0:k} enumerated (zero-probability ones too), and
//! the restricted chain, every failure-time tuple simulated from k = 0.

use crate::error::FaultChainError;
use crate::metrics::{Algorithm, Analysis, StepMetrics, p_h1, series, step_metrics};
use crate::model::{Detector, FaultComponent, Threshold, require_permanent};
use crate::response::Nominal;
use fdcert_gauss::{CompensatedSum, prob_inside, prob_outside};
use fdcert_linsys::Dynamics;

/// The transition matrix of ℓ independent fail-permanent components with
/// per-step failure probabilities q (seed 000 Sec. III-A and the Π of
/// Sec. IV-B): mode index = bit mask of the failed components (bit i =
/// component i), so {0, 1, 2, 3} ↔ {00, 10, 01, 11} for ℓ = 2.
///
/// [ref: seed000 Sec. III-A; seed000 Sec. IV-B]
pub fn fail_permanent_chain(q: &[f64]) -> Vec<Vec<f64>> {
    let m = 1usize << q.len();
    (0..m)
        .map(|a| {
            (0..m)
                .map(|b| {
                    if a & !b != 0 {
                        return 0.0; // a failed component never recovers
                    }
                    q.iter()
                        .enumerate()
                        .map(|(i, &qi)| match (a >> i & 1, b >> i & 1) {
                            (1, _) => 1.0,
                            (0, 1) => qi,
                            _ => 1.0 - qi,
                        })
                        .product()
                })
                .collect()
        })
        .collect()
}

/// One step of eq. (12) with fault input `f_j`: the residual mean at j from
/// the state mean `x`, and the state mean at j + 1.
fn mean_step<D: Dynamics>(
    det: &Detector<'_, D>,
    j: usize,
    x: &[f64],
    f_j: &[f64],
) -> Result<(f64, Vec<f64>), FaultChainError> {
    let sys = det.system;
    let n = sys.n_states();
    let s = sys.step(j)?;
    let input = |col: usize| -> f64 {
        if det.known.contains(&col) {
            det.known_input[(col - det.known.start, j)]
        } else if det.fault.contains(&col) {
            f_j[col - det.fault.start]
        } else {
            0.0
        }
    };
    let r = (0..n).map(|c| s.c[(0, c)] * x[c]).sum::<f64>()
        + (0..sys.n_inputs()).map(|c| s.d[(0, c)] * input(c)).sum::<f64>();
    let next = (0..n)
        .map(|row| {
            (0..n).map(|c| s.a[(row, c)] * x[c]).sum::<f64>()
                + (0..sys.n_inputs()).map(|c| s.b[(row, c)] * input(c)).sum::<f64>()
        })
        .collect();
    Ok((r, next))
}

/// Residual mean at k for given failure times (`None` = not failed by k),
/// by simulating eq. (12) with the summed fault input from k = 0.
fn simulated_mean<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    starts: &[Option<usize>],
    k: usize,
) -> Result<f64, FaultChainError> {
    let f = det.fault.len();
    let mut x = det.x0.clone();
    let mut lam = vec![0.0; f];
    let mut f_j = vec![0.0; f];
    for j in 0..=k {
        f_j.iter_mut().for_each(|v| *v = 0.0);
        for (c, s) in comps.iter().zip(starts) {
            if let Some(t) = *s
                && j >= t
            {
                c.signal.value_into(j - t, &mut lam);
                f_j.iter_mut().zip(&lam).for_each(|(a, b)| *a += b);
            }
        }
        let (r, next) = mean_step(det, j, &x, &f_j)?;
        if j == k {
            return Ok(r);
        }
        x = next;
    }
    unreachable!("the loop returns at j = k")
}

/// Restricted chain: every tuple (τ_1, …, τ_ℓ) with τ_i ∈ {1..k} ∪ {not yet}, simulated.
pub(crate) fn restricted<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    steps: &[usize],
    nom: &Nominal,
) -> Result<Vec<Vec<StepMetrics>>, FaultChainError> {
    let l = comps.len();
    let mut out = Vec::new();
    for &k in steps {
        let eps: Vec<f64> = thresholds.iter().map(|t| t.at(k)).collect();
        // Compensated: for ℓ = 3 and q ~ 1e-7 there are k³ terms below half an
        // ulp of the sum, which a plain sum rounds away (3e-10 of P^TP at k = 200).
        let mut sums = vec![[CompensatedSum::default(); 2]; eps.len()];
        let mut tuple = vec![0usize; l];
        loop {
            if tuple.iter().any(|&o| o > 0) {
                let starts: Vec<Option<usize>> = tuple.iter().map(|&o| (o > 0).then_some(o)).collect();
                let p: f64 = comps
                    .iter()
                    .zip(&tuple)
                    .map(|(c, &o)| if o == 0 { c.law.survival(k) } else { c.law.at(o) })
                    .product();
                if p > 0.0 {
                    let m = simulated_mean(det, comps, &starts, k)?;
                    for (a, &e) in sums.iter_mut().zip(&eps) {
                        a[0].add(p * prob_outside(e, m, nom.sd[k]));
                        a[1].add(p * prob_inside(e, m, nom.sd[k]));
                    }
                }
            }
            // Next tuple in the mixed-radix order (each digit 0..=k).
            let mut i = 0;
            while i < l {
                tuple[i] += 1;
                if tuple[i] <= k {
                    break;
                }
                tuple[i] = 0;
                i += 1;
            }
            if i == l {
                break;
            }
        }
        let failed: Vec<[f64; 3]> = sums.iter().map(|[tp, fn_]| [tp.value(), fn_.value(), 0.0]).collect();
        let healthy: f64 = comps.iter().map(|c| c.law.survival(k)).product();
        out.push(step_metrics(&eps, nom.mean[k], nom.sd[k], healthy, &failed, p_h1(comps, k)));
    }
    Ok(out)
}

/// Most sequences the general-chain enumeration will visit.
const MAX_SEQUENCES: f64 = 67_108_864.0; // 4^13

/// General chain: depth-first over θ_0 = 0, θ_1, …, θ_k on the 2^ℓ modes,
/// all transitions followed (zero-probability ones contribute zero); the
/// fault input is Σ over the failed components of λ_i(j - start_i), start_i
/// the step at which the component's current run of failure began.
pub(crate) fn general_chain<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    steps: &[usize],
    nom: &Nominal,
) -> Result<Vec<Vec<StepMetrics>>, FaultChainError> {
    let q: Vec<f64> = comps
        .iter()
        .map(|c| {
            c.law.per_step().ok_or_else(|| {
                FaultChainError::Unsupported("the general-chain enumeration needs geometric failure laws".into())
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(chain_sums(det, &MarkovChain::fail_permanent(&q), comps, thresholds, steps, nom)?.0)
}

/// A finite Markov chain on modes 0..m: transition matrix Π (rows sum to 1),
/// initial distribution π0, and for each mode the set of failed components as
/// a bit mask (bit i = component i).  Modes with no failed component form
/// H_0.  A component whose bit is set contributes λ_i(j - start) to the fault
/// input, start being the step its current run of failure began, so chains
/// in which components recover are allowed (seed 000 Sec. II, Table I row 1).
#[derive(Debug, Clone, PartialEq)]
pub struct MarkovChain {
    transition: Vec<Vec<f64>>,
    initial: Vec<f64>,
    failed: Vec<u64>,
}

impl MarkovChain {
    /// A chain, checked.
    ///
    /// # Errors
    /// Sizes that disagree, a row of Π or π0 that is not a probability vector
    /// (entries in [0, 1], sum 1 within 1e-12).
    ///
    /// [ref: support]
    pub fn new(transition: Vec<Vec<f64>>, initial: Vec<f64>, failed: Vec<u64>) -> Result<Self, FaultChainError> {
        let m = transition.len();
        for (what, len) in [("initial distribution", initial.len()), ("failed masks", failed.len())] {
            if len != m {
                return Err(FaultChainError::Dimension { what, expected: m, found: len });
            }
        }
        let check = |v: &[f64], name: &'static str| -> Result<(), FaultChainError> {
            if v.len() != m {
                return Err(FaultChainError::Dimension { what: name, expected: m, found: v.len() });
            }
            if let Some(&bad) = v.iter().find(|&&p| !(0.0..=1.0).contains(&p)) {
                return Err(FaultChainError::InvalidParameter {
                    name,
                    value: bad,
                    expected: "a probability in [0, 1]",
                });
            }
            let total: f64 = v.iter().sum();
            if (total - 1.0).abs() > 1e-12 {
                return Err(FaultChainError::InvalidParameter { name, value: total, expected: "entries summing to 1" });
            }
            Ok(())
        };
        for row in &transition {
            check(row, "transition row")?;
        }
        check(&initial, "initial distribution")?;
        Ok(MarkovChain { transition, initial, failed })
    }

    /// The chain of ℓ independent fail-permanent components ([`fail_permanent_chain`]),
    /// starting nominal.
    ///
    /// [ref: seed000 Sec. III-A]
    pub fn fail_permanent(q: &[f64]) -> Self {
        let transition = fail_permanent_chain(q);
        let m = transition.len();
        let mut initial = vec![0.0; m];
        initial[0] = 1.0;
        MarkovChain { transition, initial, failed: (0..m as u64).collect() }
    }
}

/// The metrics at `steps` over every mode sequence of `chain` (zero-probability
/// ones included), with the fault signals of `comps` (their failure laws are
/// not used: the chain says when components fail) — the O(m^{k+1})
/// brute-force row of seed 000 Table I, for small horizons (at most 4^13
/// sequences).  P(H_1,k) is the probability mass of the failed modes.
///
/// # Errors
/// As [`crate::analyze`], and a chain whose masks name more components than given.
///
/// [ref: seed000 eqs. (3)-(8); seed000 Table I]
pub fn analyze_chain<D: Dynamics>(
    det: &Detector<'_, D>,
    chain: &MarkovChain,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    at: &[usize],
) -> Result<Analysis, FaultChainError> {
    det.check(comps, thresholds)?;
    require_permanent(comps)?;
    if let Some(&bad) = chain.failed.iter().find(|&&f| f >> comps.len() != 0) {
        return Err(FaultChainError::Dimension {
            what: "failed mask bits (components)",
            expected: comps.len(),
            found: bad as usize,
        });
    }
    let steps: Vec<usize> = if at.is_empty() { (0..=det.horizon()).collect() } else { at.to_vec() };
    if let Some(&bad) = steps.iter().find(|&&k| k > det.horizon()) {
        return Err(FaultChainError::InvalidParameter {
            name: "step",
            value: bad as f64,
            expected: "within the horizon of the known input",
        });
    }
    let nom = crate::response::nominal(det, *steps.last().unwrap_or(&0))?;
    let (metrics, p_h1) = chain_sums(det, chain, comps, thresholds, &steps, &nom)?;
    Ok(Analysis {
        mean: steps.iter().map(|&k| nom.mean[k]).collect(),
        std: steps.iter().map(|&k| nom.sd[k]).collect(),
        p_h1,
        thresholds: series(thresholds, &metrics),
        k: steps,
        algorithm: Algorithm::GeneralChain,
    })
}

/// The depth-first enumeration behind [`analyze_chain`] and the GeneralChain algorithm.
fn chain_sums<D: Dynamics>(
    det: &Detector<'_, D>,
    chain: &MarkovChain,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    steps: &[usize],
    nom: &Nominal,
) -> Result<(Vec<Vec<StepMetrics>>, Vec<f64>), FaultChainError> {
    let m = chain.transition.len();
    let last = *steps.last().expect("non-empty");
    if (m as f64).powi(last as i32 + 1) > MAX_SEQUENCES {
        return Err(FaultChainError::Unsupported(format!(
            "the general-chain enumeration would visit {m}^{} sequences (at most 4^13 = 6.7e7)",
            last + 1
        )));
    }
    let neps = thresholds.len();
    // sums[k][threshold] = [TN, FP, FN, TP] over all sequences, compensated
    // (sequence probabilities span many orders of magnitude).
    let mut sums = vec![vec![[CompensatedSum::default(); 4]; neps]; last + 1];
    let mut path = vec![0usize; last + 1];
    let walk = ChainWalk { det, comps, thresholds, nom, chain, last };
    // Sequences from impossible initial modes are skipped (the transitions' zeros are not).
    for (mode, &p0) in chain.initial.iter().enumerate().filter(|(_, p)| **p > 0.0) {
        path[0] = mode;
        walk.visit(0, p0, det.x0.clone(), &mut path, &mut sums)?;
    }
    let metrics: Vec<Vec<StepMetrics>> = steps
        .iter()
        .map(|&k| {
            (0..neps)
                .map(|j| {
                    let [tn, fp, fn_, tp] = sums[k][j].map(|s| s.value());
                    let p_h1k = fn_ + tp;
                    StepMetrics {
                        p_tn: tn,
                        p_fp: fp,
                        p_fn: fn_,
                        p_tp: tp,
                        p_d: if p_h1k > 0.0 { Some((tp / p_h1k).min(1.0)) } else { None },
                        p_f: fp / (tn + fp),
                        error_bound: 0.0,
                        healthy_error_bound: 0.0,
                    }
                })
                .collect()
        })
        .collect();
    let p_h1 = steps.iter().map(|&k| sums[k].first().map_or(0.0, |s| s[2].value() + s[3].value())).collect();
    Ok((metrics, p_h1))
}

/// What the depth-first walk over mode sequences carries.
struct ChainWalk<'a, 'd, D: Dynamics> {
    det: &'a Detector<'d, D>,
    comps: &'a [FaultComponent],
    thresholds: &'a [Threshold],
    nom: &'a Nominal,
    chain: &'a MarkovChain,
    last: usize,
}

impl<D: Dynamics> ChainWalk<'_, '_, D> {
    fn visit(
        &self,
        j: usize,
        prob: f64,
        x: Vec<f64>,
        path: &mut [usize],
        sums: &mut [Vec<[CompensatedSum; 4]>],
    ) -> Result<(), FaultChainError> {
        let ChainWalk { det, comps, thresholds, nom, chain, last } = *self;
        let failed = &chain.failed;
        let f = det.fault.len();
        let mode = path[j];
        // Fault input at j from the run starts of the failed components.
        let mut f_j = vec![0.0; f];
        let mut lam = vec![0.0; f];
        for (i, c) in comps.iter().enumerate() {
            if failed[mode] >> i & 1 == 1 {
                let start = (0..=j).rev().take_while(|&t| failed[path[t]] >> i & 1 == 1).last().expect("bit set at j");
                c.signal.value_into(j - start, &mut lam);
                f_j.iter_mut().zip(&lam).for_each(|(a, b)| *a += b);
            }
        }
        let (r, next_x) = mean_step(det, j, &x, &f_j)?;
        for (t, acc) in thresholds.iter().zip(sums[j].iter_mut()) {
            let e = t.at(j);
            let (inside, outside) = (prob * prob_inside(e, r, nom.sd[j]), prob * prob_outside(e, r, nom.sd[j]));
            let first = if failed[mode] == 0 { 0 } else { 2 };
            acc[first].add(inside);
            acc[first + 1].add(outside);
        }
        if j == last {
            return Ok(());
        }
        for (next, &p) in chain.transition[mode].iter().enumerate() {
            path[j + 1] = next;
            self.visit(j + 1, prob * p, next_x.clone(), path, sums)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chain_has_the_structure_of_the_paper() {
        let (qt, qs) = (0.1, 0.2);
        let pi = fail_permanent_chain(&[qt, qs]);
        // Seed 000 Sec. IV-B, with {0, 1, 2, 3} ↔ {00, 10, 01, 11}.
        let want = [
            [(1.0 - qt) * (1.0 - qs), qt * (1.0 - qs), qs * (1.0 - qt), qt * qs],
            [0.0, 1.0 - qs, 0.0, qs],
            [0.0, 0.0, 1.0 - qt, qt],
            [0.0, 0.0, 0.0, 1.0],
        ];
        for (row, w) in pi.iter().zip(want) {
            for (a, b) in row.iter().zip(w) {
                assert!((a - b).abs() < 1e-15, "{pi:?}");
            }
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        }
    }
}
