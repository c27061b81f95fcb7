//! The worst case over Δ by branch and bound against the exact false alarm:
//! x⁺ = (a + g δ) x + n, r = x is an AR(1) residual at every δ, whose exact
//! N-step false alarm (the Nyström recursion of fdcert-gauss, an independent
//! algorithm) is maximised over a fine grid of δ; the bracket holds that
//! maximum, and meets the tolerance it was asked for.

use fdcert_certify::worst_case::{Options, Test, branch_and_bound, envelope_bound};
use fdcert_gauss::ar1_false_alarm;
use fdcert_linsys::faer::mat;
use fdcert_linsys::{StateSpace, UncertainSystem};

fn first_order(a: f64, g: f64, range: (f64, f64)) -> UncertainSystem {
    let m = StateSpace::new(
        mat![[a]].as_ref(),
        mat![[g, 1.0]].as_ref(),
        mat![[1.0], [1.0]].as_ref(),
        mat![[0.0, 0.0], [0.0, 0.0]].as_ref(),
        0.01,
    )
    .unwrap();
    UncertainSystem::new(m, &[range]).unwrap()
}

#[test]
fn branch_and_bound_brackets_the_exact_worst_case_of_an_uncertain_pole() {
    for (a, g, range, t_over_sd, frames) in [
        (0.5, 0.2, (-1.0, 1.0), 7.0, 36_000u64),
        (0.8, 0.1, (-1.0, 0.5), 6.5, 360_000),
        (0.3, 0.3, (-0.5, 1.0), 5.5, 3600),
        (0.5, 0.2, (-1.0, 1.0), 5.0, 36_000),
    ] {
        let sys = first_order(a, g, range);
        // Thresholds in units of the nominal standard deviation.
        let sd0 = (1.0 / (1.0 - a * a)).sqrt();
        let test = Test { threshold: t_over_sd * sd0, frames };
        let options = Options::default();
        let whole = envelope_bound(&sys, test, &options).unwrap().alpha_n2;
        let b = branch_and_bound(&sys, test, &options, &[range.1], whole).unwrap();
        let truth = (0..=400)
            .map(|i| {
                let d = range.0 + (range.1 - range.0) * i as f64 / 400.0;
                let pole = a + g * d;
                let beta0 = 1.0 / (1.0 - pole * pole);
                ar1_false_alarm(beta0, pole * beta0, test.threshold, frames).unwrap()
            })
            .fold(0.0f64, f64::max);
        assert!(b.lower <= truth * (1.0 + 1e-9), "a {a}: lower {:e} above the worst case {truth:e}", b.lower);
        assert!(b.upper >= truth, "a {a}: upper {:e} below the worst case {truth:e}", b.upper);
        assert!(b.upper <= whole * (1.0 + 1e-12), "a {a}: upper {:e} above the whole box's {whole:e}", b.upper);
        eprintln!("a {a}, T/σ {t_over_sd}: [{:e}, {:e}] in {} cells, truth {truth:e}", b.lower, b.upper, b.cells);
        // Where alarms are rare the lower bound is tight and the search meets its tolerance; at a
        // false alarm of 0.7 (the last case) Dawson–Sankoff's lower end is 0.78 of the truth.
        if truth < 0.01 {
            assert!(b.converged && b.upper <= 1.1 * b.lower, "a {a}: {b:?}");
            assert!(b.upper <= 1.25 * truth, "a {a}: upper/truth {}", b.upper / truth);
        }
    }
}
