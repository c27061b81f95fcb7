//! The certify chain on its three examples (docs/certify.md): the static
//! residual checked against the numbers of Hu & Seiler 2015 Sec. 5.4 through
//! the whole chain (residual generator → FDI metrics → P_S,N → threshold
//! design), the first-order residual validated by importance sampling, and
//! the aileron residual of the worst-case false alarm paper monitoring a
//! duplex pair, worst case over its gain uncertainty.

use crate::report::{Report, Verdict};
use fdcert::certify::spec::CertifySpec;
use fdcert::certify::{Kind, ValidationOptions, validate};
use fdcert::figure::write_csv;

const DIR: &str = "certify";

fn spec(name: &str) -> CertifySpec {
    fdcert::spec::load(&crate::workspace_root().join("examples").join(name)).expect("the example spec is valid")
}

fn compare(r: &mut Report, claim: &str, printed: &str, computed: f64, half_unit: f64) {
    let published: f64 = printed.parse().expect("a published number");
    let ok = (computed - published).abs() <= half_unit;
    r.check(claim, printed, &format!("{computed:.4e}"), &format!("± {half_unit:e}"), Verdict::of(ok), "");
}

/// The three examples.
pub fn examples(r: &mut Report) {
    let out = r.dir().join(DIR);
    // The static residual with the threshold optimised: Hu & Seiler 2015 Sec. 5.4 (σ = 2, f = 7).
    let mut iid = spec("certify_iid.toml");
    iid.decision.threshold = None;
    iid.decision.optimize = true;
    let p = iid.problem().expect("valid");
    let d = p.optimize().expect("the design runs");
    let sd = p.nominal_sd();
    let at = &d.at;
    compare(r, "certify, static residual f/σ = 3.5: optimal H*/σ ≈ 5.0 (Sec. 5.4)", "5.0", at.threshold / sd, 0.05);
    compare(r, "certify, static residual: P*_S,N ≈ 4.1e-4 (Sec. 5.4)", "4.1e-4", at.p_system.value, 0.05e-4);
    compare(r, "certify, static residual: N-step P̂_F at H* (Sec. 5.4)", "0.16", at.metrics.false_alarm.value, 0.005);
    compare(
        r,
        "certify, static residual: P̂_D = 1 - missed detection at k = 1 (Sec. 5.4)",
        "0.73",
        1.0 - at.metrics.missed_detection.value,
        0.005,
    );
    let kinds = [at.metrics.false_alarm.kind, at.metrics.missed_detection.kind, at.p_system.kind];
    r.note(&format!(
        "static residual: kinds {:?}; P_S,N within 1.01 of P* for H/σ in [{:.4}, {:.4}]",
        kinds.map(Kind::name),
        d.flat_interval.0 / sd,
        d.flat_interval.1 / sd
    ));
    write_csv(
        &out.join("iid_threshold_curve.csv"),
        &["threshold", "p_system"],
        &d.curve.iter().map(|&(h, v)| vec![h, v]).collect::<Vec<_>>(),
    )
    .expect("writable");
    // The first-order residual, exact, with its validation.
    let ar1 = spec("certify_ar1.toml").problem().expect("valid");
    let c = ar1.certify(5.0).expect("runs");
    let v = validate(&ar1, 5.0, &ValidationOptions { samples: 20_000, seed: 1, rel_target: None }).expect("runs");
    let inside = v.p_system.ci_low <= c.p_system.value && c.p_system.value <= v.p_system.ci_high;
    r.note(&format!(
        "first-order residual: P_S,N = {:.6e} ({}); importance sampling (seed 1, 2e4 samples per estimator) \
         {:.4e} [{:.4e}, {:.4e}]: the exact value is {} the interval",
        c.p_system.value,
        c.p_system.kind.name(),
        v.p_system.value,
        v.p_system.ci_low,
        v.p_system.ci_high,
        if inside { "inside" } else { "OUTSIDE" }
    ));
    // The aileron residual monitoring a duplex pair, worst case over δ, threshold optimised.
    let aileron = spec("certify_aileron_duplex.toml").problem().expect("valid");
    let d = aileron.optimize().expect("the design runs");
    let m = &d.at.metrics;
    r.note(&format!(
        "aileron duplex: H* = {:.4} (flat interval [{:.4}, {:.4}]); false alarm {:.4e} ({}, gridded worst {:.4e}); \
         missed detection {:.4e} ({}, gridded worst {:.4e}); P_S,N {:.6e} ({})",
        d.at.threshold,
        d.flat_interval.0,
        d.flat_interval.1,
        m.false_alarm.value,
        m.false_alarm.kind.name(),
        m.gridded_false_alarm.unwrap_or(f64::NAN),
        m.missed_detection.value,
        m.missed_detection.kind.name(),
        m.gridded_missed.unwrap_or(f64::NAN),
        d.at.p_system.value,
        d.at.p_system.kind.name()
    ));
}
