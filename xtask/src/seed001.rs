//! Hu & Seiler (worst-case false alarm) (Hu & Seiler, worst-case false alarm analysis): Fig. 4 of the
//! aileron example and the claims of Sec. V, from `fdcert::examples::aileron`
//! and `fdcert::worst_case`.

use crate::report::{Report, Verdict};
use fdcert::examples::aileron::{DisturbanceEntry, PAPER, PAPER_READING};
use fdcert::figure::write_csv;
use fdcert::gauss::{bvn_upper, extended_sidak_bound, prob_inside};
use fdcert::worst_case::{EnvelopeBound, Options, Test, WorstCase, worst_case};
use serde_json::Value;
use std::fmt::Write as _;

const DIR: &str = "seed001";

fn test() -> Test {
    Test { threshold: PAPER.threshold, frames: PAPER.frames }
}

fn analyse(entry: DisturbanceEntry, grid_points: usize) -> WorstCase {
    let sys = PAPER.system(entry).expect("the paper's parameters are valid");
    worst_case(&sys, test(), &Options { grid_points, ..Options::default() }).expect("the example is robustly stable")
}

/// A qualitative claim of the text, decided by a computed fact.
fn fact(r: &mut Report, claim: &str, published: &str, computed: String, tolerance: &str, holds: bool) {
    r.check(claim, published, &computed, tolerance, Verdict::of(holds), "");
}

/// Fig. 4: the sampled Sidak and extended Sidak bounds over Δ ∈ [-1, 1] and α_N^(2).
pub fn fig4(r: &mut Report) {
    let wc = analyse(PAPER_READING, 201);
    let env = &wc.envelope;
    let out = r.dir().join(DIR);
    let header = wc.grid_header();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    write_csv(&out.join("fig4.csv"), &header, &wc.grid_rows()).expect("writable");
    write_csv(&out.join("fig4_envelope_boundary.csv"), &EnvelopeBound::BOUNDARY_HEADER, &env.boundary_rows())
        .expect("writable");
    let figure = fdcert::plots::worst_case_figure(
        &wc,
        "Hu & Seiler (worst-case false alarm) Fig. 4: sampled bounds and α_N^(2), aileron example (T = 45, N = 3.6e5)",
    );
    r.figure(&figure, &out, "fig4");

    let ratios: Vec<f64> = wc.grid.iter().map(|g| g.extended_sidak / g.sidak).collect();
    let (rmin, rmax) = ratios.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    fact(
        r,
        "the extended Sidak bound is well below Sidak's for this example (Sec. V)",
        "1 - γ_N^(2)(Δ) better than 1 - γ_N^(1)(Δ)",
        format!("extended/Sidak in [{rmin:.3}, {rmax:.3}] over 201 Δ"),
        "ratio <= 0.8 at every Δ",
        rmax <= 0.8,
    );
    let sampled = wc.grid.iter().map(|g| g.extended_sidak).fold(0.0, f64::max).max(wc.worst.extended_sidak);
    let ratio = env.alpha_n2 / sampled;
    fact(
        r,
        "α_N^(2) is a very tight worst-case bound for the sampled extended bounds (Sec. V)",
        "very tight",
        format!("α_N^(2) = {:.6e}, max sampled = {sampled:.6e}, ratio {ratio:.5}", env.alpha_n2),
        "1 <= ratio <= 1.05",
        (1.0..=1.05).contains(&ratio),
    );
    fact(
        r,
        "the worst case is Δ = 1 (Sec. V)",
        "Δ = 1",
        format!("refined maximiser of the extended bound: Δ = {:.12}", wc.worst.delta[0]),
        "|Δ - 1| <= 1e-9",
        (wc.worst.delta[0] - 1.0).abs() <= 1e-9,
    );
    // Φ̃ contains Φ_R(·, 1): true by construction (docs/papers/seed001.md R5); what
    // is computed is how close the envelope's upper edge is to it.
    let sys = PAPER.system(PAPER_READING).expect("valid");
    let en = sys.spectral_envelope(env.panels).expect("valid");
    let omegas: Vec<f64> = en.nodes.iter().map(|n| n.omega).collect();
    let phi = sys.residual_spectrum(&[1.0], &omegas).expect("valid");
    let mut inside = true;
    let (mut attained, mut gap) = (0usize, 0.0f64);
    for (n, &v) in en.nodes.iter().zip(&phi) {
        inside &= v >= n.lower * (1.0 - 1e-12) && v <= n.upper * (1.0 + 1e-12);
        if (n.upper - v).abs() <= 1e-12 * n.upper {
            attained += 1;
        }
        gap = gap.max((n.upper - v) / n.upper);
    }
    let below =
        omegas.iter().zip(en.nodes.iter().zip(&phi)).filter(|(_, (n, v))| (n.upper - **v).abs() > 1e-12 * n.upper);
    let first_off = below.map(|(w, _)| *w).fold(f64::INFINITY, f64::min);
    fact(
        r,
        "the envelope set Φ̃ contains the worst-case spectrum Φ_R(·, Δ = 1) (Sec. V)",
        "contains",
        format!(
            "φ1 <= Φ_R(·, 1) <= φ2 at all {} nodes; Φ_R(·, 1) = φ2 at {attained}, every node below ω = \
             {first_off:.4} rad/sample; above, up to {:.2} % below φ2",
            en.nodes.len(),
            100.0 * gap
        ),
        "1e-12 relative",
        inside,
    );
    let third = wc.worst.third_order(test()).expect("valid");
    let mut note = String::new();
    let _ = writeln!(
        note,
        "Reading: the gust enters the plant input ahead of the uncertain gain (see seed001-readings). Grid: 201 Δ \
         in [-1, 1], golden-section refinement between the best point's neighbours."
    );
    let _ = writeln!(
        note,
        "\nAt Δ = 1: β0 = {:.9}, β1 = {:.9} (ρ = {:.6}), β2 = {:.9}; P1 = {:.6e}; Sidak {:.6e}; extended Sidak {:.6e}; \
         third-order bound (beyond the paper, ref. [9]) {third:.6e}.",
        wc.worst.beta0,
        wc.worst.beta1,
        wc.worst.beta1 / wc.worst.beta0,
        wc.worst.beta2,
        wc.worst.p1,
        wc.worst.sidak,
        wc.worst.extended_sidak
    );
    let _ = writeln!(
        note,
        "\nSpectral envelope: φ1, φ2 exact at each frequency (extremes of a ratio of quadratics in δ), {} panels × 8 \
         Gauss-Legendre nodes (graded at the poles), accepted when α_N^(2) changed by {:.1e} < 1e-6 from half as many. \
         α_N^(2) = {:.6e} is attained by {:?}(c = {:.4}). β0 over Φ̃: [{:.9}, {:.9}]; the upper end bounds the robust H2 \
         value β0* of eq. (14) (method: the envelope integral of eq. (30)), giving the worst-case Sidak bound (19) \
         {:.6e}.",
        env.panels,
        env.last_change,
        env.alpha_n2,
        env.attained_at.operator,
        env.attained_at.c,
        env.beta0_range.0,
        env.beta0_range.1,
        env.robust_sidak
    );
    r.note(&note);
}

/// Where the gust enters: the three readings the text allows, and the one the paper's claims select.
pub fn readings(r: &mut Report) {
    let mut table = String::from(
        "| where w enters | worst Δ | extended bound at worst Δ | Sidak at worst Δ | α_N^(2) | α / max sampled |\n|---|---|---|---|---|---|\n",
    );
    let mut at_one = Vec::new();
    for entry in DisturbanceEntry::ALL {
        let wc = analyse(entry, 101);
        let env = &wc.envelope;
        let _ = writeln!(
            table,
            "| {}{} | {:.6} | {:.4e} | {:.4e} | {:.4e} | {:.5} |",
            entry.name(),
            if entry == PAPER_READING { " (used)" } else { "" },
            wc.worst.delta[0],
            wc.worst.extended_sidak,
            wc.worst.sidak,
            env.alpha_n2,
            env.alpha_n2 / wc.worst.extended_sidak
        );
        if (wc.worst.delta[0] - 1.0).abs() <= 1e-9 {
            at_one.push(entry);
        }
    }
    fact(
        r,
        "of the readings of Figs. 1-3 (lost), exactly one has its worst case at Δ = 1, as the paper states; it is used",
        "worst case Δ = 1",
        format!("readings with worst Δ = 1: {:?}", at_one.iter().map(|e| e.name()).collect::<Vec<_>>()),
        "exactly the used reading",
        at_one == [PAPER_READING],
    );
    r.note(&table);
}

/// The extended bound computed as the paper did (a generic bivariate CDF on
/// the rectangle, then (Q2/Q1)^(N-2) Q2 in double precision) beside fdcert's.
pub fn cancellation(r: &mut Report) {
    let reference = std::fs::read_to_string(crate::workspace_root().join("testdata/seed001/aileron.json"))
        .expect("testdata/seed001/aileron.json (testdata/gen/seed001.py)");
    let doc: Value = serde_json::from_str(&reference).expect("reference JSON");
    let sys = PAPER.system(PAPER_READING).expect("valid");
    let beta = sys.residual_autocovariances(&[1.0], 1).expect("stable");
    let (b0, b1) = (beta[0], beta[1]);
    let rho = b1 / b0;
    let n = PAPER.frames;
    let mut table = String::from(
        "| T | mpmath reference | fdcert | rel. error | generic-CDF route | rel. error |\n|---|---|---|---|---|---|\n",
    );
    let mut worst_ours = 0.0f64;
    let mut generic_errors = Vec::new();
    for case in doc["delta_one_thresholds"].as_array().expect("thresholds") {
        let t_abs = case["threshold"].as_f64().expect("threshold");
        let want = case["extended_sidak"][0].as_f64().expect("hi") + case["extended_sidak"][1].as_f64().expect("lo");
        let ours = extended_sidak_bound(b0, b1, t_abs, n).expect("valid");
        let t = t_abs / b0.sqrt();
        // P(|X| <= t, |Y| <= t) from the CDF F(h, k) = P(X > -h, Y > -k) by inclusion-exclusion.
        let cdf = |h: f64, k: f64| bvn_upper(-h, -k, rho);
        let q2 = cdf(t, t) - cdf(-t, t) - cdf(t, -t) + cdf(-t, -t);
        let q1 = prob_inside(t, 0.0, 1.0);
        let generic = 1.0 - (q2 / q1).powf((n - 2) as f64) * q2;
        let (e_ours, e_gen) = (((ours - want) / want).abs(), ((generic - want) / want).abs());
        worst_ours = worst_ours.max(e_ours);
        generic_errors.push(e_gen);
        let _ =
            writeln!(table, "| {t_abs} | {want:.10e} | {ours:.10e} | {e_ours:.1e} | {generic:.10e} | {e_gen:.1e} |");
    }
    fact(
        r,
        "fdcert's extended bound at Δ = 1 agrees with an independent mpmath computation at T = 40 … 60",
        "(reference: testdata/gen/seed001.py)",
        format!("worst relative error {worst_ours:.1e}"),
        "1e-9 relative",
        worst_ours <= 1e-9,
    );
    let last = generic_errors.last().copied().unwrap_or(0.0);
    fact(
        r,
        "computed as the paper did (generic bivariate CDF, Q2/Q1 in double precision), the bound loses its digits as it shrinks",
        "(docs/papers/seed001.md R8)",
        format!("relative error {:.1e} at T = 40 … {last:.1e} at T = 60 (table in the notes)", generic_errors[0]),
        "error >= 1e-2 at T = 60",
        last >= 1e-2,
    );
    r.note(&format!(
        "The generic route uses fdcert's own tail-accurate bivariate orthant for the CDF, so its error is only the \
         cancellation of forming Q2 ≈ 1 by inclusion-exclusion and raising Q2/Q1 to the power N - 2 = 359998 in double \
         precision; MATLAB's mvncdf, with its default absolute tolerance, does worse.\n\n{table}"
    ));
}
