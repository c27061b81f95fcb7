//! `fdcert certify --json` on the certify examples against the independent
//! references of testdata/certify/brackets.json (testdata/gen/brackets.py:
//! the residual's statistics from the spec by scipy, both metrics by
//! importance sampling or closed forms): each metric's bracket
//! [`lower`, `upper`] holds the reference, its 95 % interval widened to 4
//! standard errors (fixed before the comparison: some 20 checks).  The
//! optimised examples are certified at the reference's thresholds.

use serde_json::Value;
use std::path::Path;
use std::process::Command;

#[test]
fn certify_brackets_hold_the_reference_values_of_the_examples() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let reference: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("testdata/certify/brackets.json")).unwrap()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let mut worst = (1.0f64, 1.0f64);
    for (i, case) in reference["examples"].as_array().unwrap().iter().enumerate() {
        let spec = case["spec"].as_str().unwrap();
        let h = case["threshold"].as_f64().unwrap();
        let text = std::fs::read_to_string(root.join(spec)).unwrap();
        let fixed: String = text
            .lines()
            .map(|l| {
                if l.starts_with("optimize = true") || l.starts_with("threshold = ") {
                    format!("threshold = {h:?}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n");
        let path = dir.path().join(format!("case{i}.toml"));
        std::fs::write(&path, fixed).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_fdcert")).args(["certify", "--json"]).arg(&path).output().unwrap();
        assert!(out.status.success(), "{spec} at H = {h}: {}", String::from_utf8_lossy(&out.stderr));
        let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
        for (metric, ours) in [("false_alarm", &doc["false_alarm"]), ("missed_detection", &doc["missed_detection"])] {
            let r = &case[metric];
            let (v, lo, hi) =
                (r["value"].as_f64().unwrap(), r["ci_low"].as_f64().unwrap(), r["ci_high"].as_f64().unwrap());
            let k = 4.0 / 1.96;
            let (low, high) = (v - k * (v - lo), v + k * (hi - v));
            let (lower, upper) = (ours["lower"].as_f64().unwrap(), ours["upper"].as_f64().unwrap());
            assert!(lower <= high, "{spec} at H = {h}, {metric}: lower {lower:e} above the reference {v:e}");
            assert!(upper >= low, "{spec} at H = {h}, {metric}: upper {upper:e} below the reference {v:e}");
            eprintln!(
                "{spec} H = {h:.6} {metric}: [{lower:.4e}, {upper:.4e}] reference {v:.4e}: upper/ref {:.3}, lower/ref {:.3e}",
                upper / v,
                lower / v
            );
            worst = (worst.0.max(upper / v), worst.1.min(lower / v));
        }
    }
    eprintln!("examples: upper/reference at most {:.3}, lower/reference at least {:.3e}", worst.0, worst.1);
}
