//! The two brute-force rows of seed 000 Table I, kept as oracles for the
//! fast algorithms: the general Markov chain on the 2^ℓ binary-labelled
//! modes, every sequence θ_{0:k} enumerated (zero-probability ones too), and
//! the restricted chain, every failure-time tuple simulated from k = 0.

use crate::error::FaultChainError;
use crate::metrics::{StepData, StepMetrics, p_h1, step_metrics};
use crate::model::{Detector, FaultComponent, Threshold};
use crate::response::Nominal;
use fdcert_gauss::{prob_inside, prob_outside};
use fdcert_linsys::Dynamics;

/// The transition matrix of ℓ independent fail-permanent components with
/// per-step failure probabilities q (seed 000 Sec. III-A and the Π of
/// Sec. IV-B): mode index = bit mask of the failed components (bit i =
/// component i), so {0, 1, 2, 3} ↔ {00, 10, 01, 11} for ℓ = 2.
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

/// Residual mean at k for given failure times (`None` = not failed by k),
/// by simulating eq. (12) with the summed fault input from k = 0.
fn simulated_mean<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    starts: &[Option<usize>],
    k: usize,
) -> Result<f64, FaultChainError> {
    let sys = det.system;
    let (n, f) = (sys.n_states(), det.fault.len());
    let mut x = det.x0.clone();
    let mut lam = vec![0.0; f];
    let mut f_k = vec![0.0; f];
    for j in 0..=k {
        f_k.iter_mut().for_each(|v| *v = 0.0);
        for (c, s) in comps.iter().zip(starts) {
            if let Some(t) = *s
                && j >= t
            {
                c.signal.value_into(j - t, &mut lam);
                f_k.iter_mut().zip(&lam).for_each(|(a, b)| *a += b);
            }
        }
        let s = sys.step(j)?;
        let input = |col: usize| -> f64 {
            if det.known.contains(&col) {
                det.known_input[(col - det.known.start, j)]
            } else if det.fault.contains(&col) {
                f_k[col - det.fault.start]
            } else {
                0.0
            }
        };
        if j == k {
            return Ok((0..n).map(|c| s.c[(0, c)] * x[c]).sum::<f64>()
                + (0..sys.n_inputs()).map(|c| s.d[(0, c)] * input(c)).sum::<f64>());
        }
        x = (0..n)
            .map(|r| {
                (0..n).map(|c| s.a[(r, c)] * x[c]).sum::<f64>()
                    + (0..sys.n_inputs()).map(|c| s.b[(r, c)] * input(c)).sum::<f64>()
            })
            .collect();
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
        let mut failed = vec![[0.0; 3]; eps.len()];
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
                    for (a, &e) in failed.iter_mut().zip(&eps) {
                        a[0] += p * prob_outside(e, m, nom.sd[k]);
                        a[1] += p * prob_inside(e, m, nom.sd[k]);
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
        let survival: Vec<f64> = comps.iter().map(|c| c.law.survival(k)).collect();
        let d = StepData {
            k,
            base: nom.mean[k],
            sd: nom.sd[k],
            eps: &eps,
            resp: &[],
            pmf: &[],
            survival: &survival,
            cutoff: None,
        };
        out.push(step_metrics(&d, &failed, p_h1(comps, k)));
    }
    Ok(out)
}

/// Most sequences the general-chain enumeration will visit.
const MAX_SEQUENCES: f64 = 6.8e7; // 4^13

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
    let pi = fail_permanent_chain(&q);
    let m = pi.len();
    let last = *steps.last().expect("non-empty");
    if (m as f64).powi(last as i32) > MAX_SEQUENCES {
        return Err(FaultChainError::Unsupported(format!(
            "the general-chain enumeration would visit {m}^{last} sequences (at most 4^13)"
        )));
    }
    let neps = thresholds.len();
    // sums[k][threshold] = [TN, FP, FN, TP] over all sequences.
    let mut sums = vec![vec![[0.0f64; 4]; neps]; last + 1];
    let mut path = vec![0usize; last + 1];
    dfs(det, comps, thresholds, nom, &pi, 0, 1.0, det.x0.clone(), &mut path, last, &mut sums)?;
    Ok(steps
        .iter()
        .map(|&k| {
            let p_h1k = p_h1(comps, k);
            (0..neps)
                .map(|j| {
                    let [tn, fp, fn_, tp] = sums[k][j];
                    StepMetrics {
                        p_tn: tn,
                        p_fp: fp,
                        p_fn: fn_,
                        p_tp: tp,
                        p_d: if p_h1k > 0.0 { Some((tp / p_h1k).min(1.0)) } else { None },
                        p_f: fp / (tn + fp),
                        error_bound: 0.0,
                    }
                })
                .collect()
        })
        .collect())
}

#[allow(clippy::too_many_arguments)]
fn dfs<D: Dynamics>(
    det: &Detector<'_, D>,
    comps: &[FaultComponent],
    thresholds: &[Threshold],
    nom: &Nominal,
    pi: &[Vec<f64>],
    j: usize,
    prob: f64,
    x: Vec<f64>,
    path: &mut [usize],
    last: usize,
    sums: &mut [Vec<[f64; 4]>],
) -> Result<(), FaultChainError> {
    let sys = det.system;
    let (n, f) = (sys.n_states(), det.fault.len());
    let mode = path[j];
    // Fault input at j from the run starts of the failed components.
    let mut f_j = vec![0.0; f];
    let mut lam = vec![0.0; f];
    for (i, c) in comps.iter().enumerate() {
        if mode >> i & 1 == 1 {
            let start = (0..=j).rev().take_while(|&t| path[t] >> i & 1 == 1).last().expect("bit set at j");
            c.signal.value_into(j - start, &mut lam);
            f_j.iter_mut().zip(&lam).for_each(|(a, b)| *a += b);
        }
    }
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
    for (t, acc) in thresholds.iter().zip(sums[j].iter_mut()) {
        let e = t.at(j);
        let (inside, outside) = (prob * prob_inside(e, r, nom.sd[j]), prob * prob_outside(e, r, nom.sd[j]));
        if mode == 0 {
            acc[0] += inside;
            acc[1] += outside;
        } else {
            acc[2] += inside;
            acc[3] += outside;
        }
    }
    if j == last {
        return Ok(());
    }
    let next_x: Vec<f64> = (0..n)
        .map(|row| {
            (0..n).map(|c| s.a[(row, c)] * x[c]).sum::<f64>()
                + (0..sys.n_inputs()).map(|c| s.b[(row, c)] * input(c)).sum::<f64>()
        })
        .collect();
    for (next, &p) in pi[mode].iter().enumerate() {
        path[j + 1] = next;
        dfs(det, comps, thresholds, nom, pi, j + 1, prob * p, next_x.clone(), path, last, sums)?;
    }
    Ok(())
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
