//! Seed 001's aileron example against an independent mpmath implementation
//! (testdata/seed001/aileron.json, made by testdata/gen/seed001.py), the
//! shipped spec file against the library, the bounds' ordering properties,
//! and a Monte Carlo simulation of the N-frame false alarm probability.

use fdcert::examples::aileron::{DisturbanceEntry, PAPER, PAPER_READING};
use fdcert::linsys::{StateSpace, UncertainSystem, faer::mat};
use fdcert::spec::{WorstCaseSpec, load};
use fdcert::worst_case::{Options, Test, bounds_at, envelope_bound, worst_case};
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rand_distr::{Distribution, StandardNormal};
use serde_json::Value;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn pair(v: &Value, key: &str) -> f64 {
    let p = v[key].as_array().unwrap_or_else(|| panic!("{key} in {v}"));
    p[0].as_f64().unwrap() + p[1].as_f64().unwrap()
}

#[test]
fn aileron_bounds_match_the_mpmath_reference() {
    let text = std::fs::read_to_string(root().join("testdata/seed001/aileron.json")).unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let sys = PAPER.system(PAPER_READING).unwrap();
    let test = Test { threshold: PAPER.threshold, frames: PAPER.frames };
    let mut worst = [0.0f64; 2];
    for c in doc["cases"].as_array().unwrap() {
        let delta = c["delta"].as_f64().unwrap();
        let got = bounds_at(&sys, &[delta], test).unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let stats = [("beta0", got.beta0), ("beta1", got.beta1), ("beta2", got.beta2)];
        for (k, v) in stats {
            let e = rel(v, pair(c, k));
            worst[0] = worst[0].max(e);
            assert!(e < 1e-12, "δ = {delta}, {k}: {v} vs {}", pair(c, k));
        }
        let mut bounds = vec![("p1", got.p1), ("sidak", got.sidak), ("extended_sidak", got.extended_sidak)];
        if c.get("third_order").is_some() {
            bounds.push(("third_order", got.third_order(test).unwrap()));
        }
        for (k, v) in bounds {
            let e = rel(v, pair(c, k));
            worst[1] = worst[1].max(e);
            assert!(e < 1e-9, "δ = {delta}, {k}: {v:e} vs {:e} (relative {e:e})", pair(c, k));
        }
    }
    eprintln!("worst relative error: covariances {:.1e}, bounds {:.1e}", worst[0], worst[1]);
}

#[test]
fn state_space_and_spectrum_routes_agree() {
    // Seed 001 eq. (6): β_l = (1/π) ∫_0^π Φ_R(ω) cos(lω) dω, against the Lyapunov route.
    let sys = PAPER.system(PAPER_READING).unwrap();
    for d in [-1.0, 0.25, 1.0] {
        let ss = sys.residual_autocovariances(&[d], 2).unwrap();
        let spec = fdcert::linsys::autocovariances_from_spectrum(&sys.at(&[d]).unwrap(), 2, None).unwrap();
        for l in 0..=2 {
            let e = ((spec[l][(0, 0)] - ss[l]) / ss[0]).abs();
            assert!(e < 1e-12, "δ = {d}, lag {l}: spectrum {} vs state space {}", spec[l][(0, 0)], ss[l]);
        }
    }
}

#[test]
fn the_paper_reading_is_the_one_with_worst_case_at_delta_one() {
    let test = Test { threshold: PAPER.threshold, frames: PAPER.frames };
    let options = Options { grid_points: 21, ..Options::default() };
    for entry in DisturbanceEntry::ALL {
        let wc = worst_case(&PAPER.system(entry).unwrap(), test, &options).unwrap();
        let at_one = (wc.worst.delta[0] - 1.0).abs() < 1e-9;
        assert_eq!(at_one, entry == PAPER_READING, "{entry:?}: worst δ = {}", wc.worst.delta[0]);
        let env = wc.envelope;
        for g in &wc.grid {
            assert!(
                env.alpha_n2 >= g.extended_sidak,
                "{entry:?}: α {} < {} at δ = {}",
                env.alpha_n2,
                g.extended_sidak,
                g.delta[0]
            );
        }
    }
}

#[test]
fn shipped_spec_is_the_library_example() {
    let spec: WorstCaseSpec = load(&root().join("examples/aileron.toml")).unwrap();
    let from_file = spec.system().unwrap();
    let lib = PAPER.m(PAPER_READING).unwrap();
    let m = from_file.m();
    for (x, y) in [(m.a(), lib.a()), (m.b(), lib.b()), (m.c(), lib.c()), (m.d(), lib.d())] {
        assert_eq!((x.nrows(), x.ncols()), (y.nrows(), y.ncols()));
        for i in 0..x.nrows() {
            for j in 0..x.ncols() {
                assert_eq!(x[(i, j)], y[(i, j)], "entry ({i}, {j})");
            }
        }
    }
    assert_eq!((spec.threshold, spec.frames), (PAPER.threshold, PAPER.frames));
    assert_eq!(from_file.ranges(), &[PAPER.delta_range]);
}

/// x⁺ = a x + w_Δ + n1, z = x, r = x + c·n2: an uncertain first-order residual.
fn first_order(a: f64, c: f64, lo: f64, hi: f64) -> UncertainSystem {
    let m = StateSpace::new(
        mat![[a]].as_ref(),
        mat![[1.0, 1.0, 0.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[0.0, 0.0, 0.0], [0.0, 0.0, c]].as_ref(),
        1.0,
    )
    .unwrap();
    UncertainSystem::new(m, &[(lo, hi)]).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// α_N^(2) bounds every sampled extended bound, and the bounds at one Δ
    /// are ordered: third order <= extended <= Sidak.
    #[test]
    fn envelope_bounds_every_sampled_delta(a in 0.2f64..0.9, c in 0.0f64..2.0, lo in -0.1f64..0.0,
                                          hi in 0.0f64..0.08, t_sd in 2.5f64..5.0, n in 10u64..2000) {
        let sys = first_order(a, c, lo, hi);
        let b = bounds_at(&sys, &[0.0], Test { threshold: 1.0, frames: 2 }).unwrap();
        let test = Test { threshold: t_sd * b.beta0.sqrt(), frames: n };
        let env = envelope_bound(&sys, test, &Options::default()).unwrap();
        for i in 0..=8 {
            let d = if i == 8 { hi } else { (lo + (hi - lo) * f64::from(i) / 8.0).min(hi) };
            let g = bounds_at(&sys, &[d], test).unwrap();
            prop_assert!(env.alpha_n2 >= g.extended_sidak * (1.0 - 1e-9), "α {} < {} at δ = {d}", env.alpha_n2, g.extended_sidak);
            prop_assert!(g.extended_sidak <= g.sidak * (1.0 + 1e-12));
            let third = g.third_order(test).unwrap();
            prop_assert!(third <= g.extended_sidak * (1.0 + 1e-9), "third {third} > extended {}", g.extended_sidak);
        }
    }
}

#[test]
fn simulated_false_alarm_lies_below_the_bounds() {
    // The aileron residual at δ = 1 over N = 1000 frames with T = 24, where
    // P_N is about 1e-2: simulate Δ ⋆ M from its stationary state.  The
    // residual is dominated by the slow gust (pole 0.995), so its crossings
    // cluster and the bounds, which see only one or two lags, sit well above
    // the simulated value.
    let sys = PAPER.system(PAPER_READING).unwrap();
    let cl = sys.at(&[1.0]).unwrap();
    let test = Test { threshold: 24.0, frames: 1000 };
    let b = bounds_at(&sys, &[1.0], test).unwrap();
    let third = b.third_order(test).unwrap();
    // The stationary state covariance, factored, to start each run in steady state.
    let x_cov = fdcert::linsys::dlyap(cl.a(), (cl.b() * cl.b().transpose()).as_ref()).unwrap();
    let chol = x_cov.llt(fdcert::linsys::faer::Side::Lower).unwrap().L().to_owned();
    // Plain arrays: faer's checked indexing is slow in an unoptimised test build.
    let a: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cl.a()[(i, j)]));
    let bm: [[f64; 2]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| cl.b()[(i, j)]));
    let c: [f64; 3] = std::array::from_fn(|j| cl.c()[(0, j)]);
    let d: [f64; 2] = std::array::from_fn(|j| cl.d()[(0, j)]);
    let chol: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| chol[(i, j)]));
    let runs = 20_000u32;
    let mut rng = ChaCha20Rng::seed_from_u64(0x5eed_0011);
    let mut normal = || -> f64 { StandardNormal.sample(&mut rng) };
    let mut alarms = 0u32;
    for _ in 0..runs {
        let z: [f64; 3] = [normal(), normal(), normal()];
        let mut x = [0.0f64; 3];
        for i in 0..3 {
            x[i] = (0..=i).map(|j| chol[i][j] * z[j]).sum();
        }
        let mut fired = false;
        for _ in 0..test.frames {
            let n = [normal(), normal()];
            let r = (0..3).map(|j| c[j] * x[j]).sum::<f64>() + d[0] * n[0] + d[1] * n[1];
            fired |= r.abs() > test.threshold;
            let mut nx = [0.0f64; 3];
            for (i, v) in nx.iter_mut().enumerate() {
                *v = (0..3).map(|j| a[i][j] * x[j]).sum::<f64>() + bm[i][0] * n[0] + bm[i][1] * n[1];
            }
            x = nx;
        }
        alarms += u32::from(fired);
    }
    let p = f64::from(alarms) / f64::from(runs);
    let se = (p * (1.0 - p) / f64::from(runs)).sqrt();
    eprintln!(
        "simulated P_N = {p:.5} ± {se:.5} (1 s.e., {runs} runs); bounds: third order {third:.5}, extended {:.5}, Sidak {:.5}",
        b.extended_sidak, b.sidak
    );
    assert!(p > 2e-3 && p < 5e-2, "the case should have P_N near 1e-2, got {p}");
    // One-sided tests at z = 3.09: a correct bound fails each with probability <= 0.1 %.
    for (name, v) in [("third-order", third), ("extended Sidak", b.extended_sidak), ("Sidak", b.sidak)] {
        assert!(v >= p - 3.09 * se, "{name} bound {v} below simulated {p} - 3.09 × {se}");
    }
}
