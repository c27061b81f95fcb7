//! Accuracy against mpmath reference values (testdata/gauss/*.json, made by
//! testdata/gen/gauss.py at 45 digits).  Each test prints the worst relative
//! error it saw (`cargo test -p fdcert-gauss --test reference -- --nocapture`)
//! and asserts the bound the function documents.

use fdcert_gauss as g;
use serde_json::Value;
use std::path::PathBuf;

fn load(name: &str) -> Vec<Value> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/gauss").join(format!("{name}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc: Value = serde_json::from_str(&text).expect("reference JSON");
    doc["cases"].as_array().expect("cases").clone()
}

fn num(v: &Value, key: &str) -> f64 {
    v[key].as_f64().unwrap_or_else(|| panic!("field {key} in {v}"))
}

/// The reference as (hi, lo).
fn reference(v: &Value, key: &str) -> (f64, f64) {
    let p = v[key].as_array().unwrap_or_else(|| panic!("field {key} in {v}"));
    (p[0].as_f64().unwrap(), p[1].as_f64().unwrap())
}

/// Relative error of `got` against hi + lo; `None` for a subnormal or zero
/// reference, where only an absolute error is meaningful.
fn rel_err(got: f64, (hi, lo): (f64, f64)) -> Option<f64> {
    if hi.abs() < f64::MIN_POSITIVE {
        return None;
    }
    Some((((got - hi) - lo) / hi).abs())
}

/// Tracks the worst relative error and checks subnormal results absolutely.
struct Worst {
    name: &'static str,
    bound: f64,
    worst: f64,
    at: String,
    count: usize,
}

impl Worst {
    fn new(name: &'static str, bound: f64) -> Self {
        Worst { name, bound, worst: 0.0, at: String::new(), count: 0 }
    }

    fn see(&mut self, got: f64, want: (f64, f64), at: impl Fn() -> String) {
        self.count += 1;
        match rel_err(got, want) {
            Some(e) => {
                if e.is_nan() || e > self.worst {
                    self.worst = e;
                    self.at = at();
                }
            }
            None => {
                let abs = (got - want.0).abs();
                assert!(abs <= 4.0 * 5e-324, "{}: subnormal result {got:e} vs {:e} at {}", self.name, want.0, at());
            }
        }
    }

    fn finish(self) {
        eprintln!(
            "{:>16}: worst relative error {:.2e} over {} cases (at {})",
            self.name, self.worst, self.count, self.at
        );
        assert!(
            self.worst <= self.bound,
            "{}: worst relative error {:e} > {:e} at {}",
            self.name,
            self.worst,
            self.bound,
            self.at
        );
    }
}

#[test]
fn erf_and_erfc() {
    let mut we = Worst::new("erf", 1e-15);
    let mut wc = Worst::new("erfc", 1e-15);
    for c in load("erf") {
        let x = num(&c, "x");
        we.see(g::erf(x), reference(&c, "erf"), || format!("x = {x:e}"));
        wc.see(g::erfc(x), reference(&c, "erfc"), || format!("x = {x:e}"));
    }
    we.finish();
    wc.finish();
}

#[test]
fn normal_distribution() {
    let mut wc = Worst::new("norm_cdf", 1e-14);
    let mut ws = Worst::new("norm_sf", 1e-14);
    let mut wp = Worst::new("norm_pdf", 1e-15);
    for c in load("normal") {
        let x = num(&c, "x");
        wc.see(g::norm_cdf(x), reference(&c, "cdf"), || format!("x = {x:e}"));
        ws.see(g::norm_sf(x), reference(&c, "sf"), || format!("x = {x:e}"));
        wp.see(g::norm_pdf(x), reference(&c, "pdf"), || format!("x = {x:e}"));
    }
    wc.finish();
    ws.finish();
    wp.finish();
    let mut wl = Worst::new("ln_norm_sf", 1e-14);
    for c in load("ln_norm_sf") {
        let x = num(&c, "x");
        wl.see(g::ln_norm_sf(x), reference(&c, "ln_sf"), || format!("x = {x:e}"));
    }
    wl.finish();
}

/// norm_isf within 1e-13 |x| + 1e-15 of Q⁻¹(p) (an absolute part where x
/// crosses 0 at p = 1/2), and below 1/2 the first double past the computed tail's crossing.
#[test]
fn normal_inverse_tail() {
    let (mut worst, mut at) = (0.0f64, 0.0);
    for c in load("norm_isf") {
        let p = num(&c, "p");
        let (hi, lo) = reference(&c, "isf");
        let x = g::norm_isf(p).unwrap();
        let scaled = ((x - hi) - lo).abs() / (1e-13 * hi.abs() + 1e-15);
        if scaled > worst {
            (worst, at) = (scaled, p);
        }
        let crossing = p >= 0.5 || (g::norm_sf(x) <= p && g::norm_sf(x.next_down()) > p);
        assert!(crossing, "p = {p:e}: x = {x:e} is not the crossing");
    }
    eprintln!("        norm_isf: worst error {worst:.2e} of 1e-13 |x| + 1e-15 (at p = {at:e})");
    assert!(worst <= 1.0, "norm_isf: error {worst} times the documented bound at p = {at:e}");
    for bad in [0.0, 1.0, -0.5, f64::NAN, f64::INFINITY] {
        assert!(g::norm_isf(bad).unwrap_err().to_string().contains("p ="), "{bad}");
    }
}

#[test]
fn interval_probabilities() {
    let mut wo = Worst::new("prob_outside", 1e-13);
    let mut wi = Worst::new("prob_inside", 1e-13);
    for c in load("interval") {
        let (eps, mean, sd) = (num(&c, "eps"), num(&c, "mean"), num(&c, "sd"));
        let at = || format!("eps = {eps:e}, mean = {mean:e}, sd = {sd:e}");
        wo.see(g::prob_outside(eps, mean, sd), reference(&c, "outside"), at);
        wi.see(g::prob_inside(eps, mean, sd), reference(&c, "inside"), at);
        // The batch forms agree bit for bit.
        let mut out = [0.0];
        g::prob_outside_batch(eps, &[mean], sd, &mut out).unwrap();
        assert_eq!(out[0].to_bits(), g::prob_outside(eps, mean, sd).to_bits());
    }
    wo.finish();
    wi.finish();
}

#[test]
fn bivariate_upper_orthant() {
    let mut w = Worst::new("bvn_upper", 1e-12);
    for c in load("bvn_upper") {
        let (h, k, rho) = (num(&c, "h"), num(&c, "k"), num(&c, "rho"));
        w.see(g::bvn_upper(h, k, rho), reference(&c, "p"), || format!("h = {h}, k = {k}, rho = {rho}"));
    }
    w.finish();
}

#[test]
fn box_probabilities() {
    let mut we = Worst::new("box_escape", 1e-12);
    let mut ws = Worst::new("box_stay", 1e-12);
    for c in load("box") {
        let (t, rho) = (num(&c, "t"), num(&c, "rho"));
        we.see(g::box_escape(t, rho), reference(&c, "escape"), || format!("t = {t}, rho = {rho}"));
        ws.see(g::box_stay(t, rho), reference(&c, "stay"), || format!("t = {t}, rho = {rho}"));
    }
    we.finish();
    ws.finish();
}

#[test]
fn sidak_bounds() {
    let mut w = Worst::new("sidak_bound", 1e-13);
    for c in load("sidak") {
        let (p1, n) = (num(&c, "p1"), c["n"].as_u64().unwrap());
        w.see(g::sidak_bound(p1, n).unwrap(), reference(&c, "bound"), || format!("p1 = {p1:e}, n = {n}"));
    }
    w.finish();
    let mut w = Worst::new("extended_sidak", 1e-10);
    for c in load("extended_sidak") {
        let (b0, b1, t, n) = (num(&c, "beta0"), num(&c, "beta1"), num(&c, "threshold"), c["n"].as_u64().unwrap());
        let got = g::extended_sidak_bound(b0, b1, t, n).unwrap();
        w.see(got, reference(&c, "bound"), || format!("beta0 = {b0}, beta1 = {b1}, T = {t}, n = {n}"));
    }
    w.finish();
}

/// The seed 001 references (testdata/seed001/ar1.json, made by testdata/gen/seed001.py).
fn load_seed001(key: &str) -> Vec<Value> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../testdata/seed001/ar1.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let doc: Value = serde_json::from_str(&text).expect("reference JSON");
    doc[key].as_array().expect("cases").clone()
}

#[test]
fn trivariate_escape() {
    let mut w = Worst::new("box3_escape", 1e-10);
    for c in load_seed001("box3_escape") {
        let (t, r1, r2) = (num(&c, "t"), num(&c, "rho1"), num(&c, "rho2"));
        w.see(g::box3_escape(t, r1, r2), reference(&c, "value"), || format!("t = {t}, rho1 = {r1}, rho2 = {r2}"));
    }
    w.finish();
}

#[test]
fn ar1_exact_false_alarm() {
    // The reference is a dense 1600-node Gauss-Legendre iteration in double
    // precision summed over every frame; its own error is near 1e-12.
    let mut w = Worst::new("ar1_false_alarm", 1e-10);
    for c in load_seed001("ar1_false_alarm") {
        let (rho, t, n) = (num(&c, "rho"), num(&c, "t"), c["n"].as_u64().unwrap());
        w.see(g::ar1_false_alarm(1.0, rho, t, n).unwrap(), reference(&c, "value"), || {
            format!("rho = {rho}, t = {t}, n = {n}")
        });
    }
    w.finish();
}
