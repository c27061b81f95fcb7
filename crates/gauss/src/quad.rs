//! Globally adaptive 7/15-point Gauss-Kronrod quadrature with a relative
//! tolerance, for the positive, log-concave integrands of the bivariate
//! module.  No allocation: the panels live in a fixed array.

/// Kronrod abscissae on [-1, 1] (non-negative half; odd indices are the Gauss
/// nodes), QUADPACK's `qk15` table.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights for [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_225,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights for the nodes XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] =
    [0.129_484_966_168_869_7, 0.279_705_391_489_276_7, 0.381_830_050_505_118_9, 0.417_959_183_673_469_4];

/// One panel's Kronrod estimate and |Kronrod - Gauss|.
#[inline]
fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let dx = h * XGK[j];
        let pair = f(c - dx) + f(c + dx);
        k += WGK[j] * pair;
        if j % 2 == 1 {
            g += WG[j / 2] * pair;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// The 15 Kronrod nodes and weights on [a, b] (a rule exact to degree 22),
/// for callers that need the nodes themselves.
pub(crate) fn kronrod_nodes(a: f64, b: f64) -> [(f64, f64); 15] {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let mut out = [(c, WGK[7] * h); 15];
    for j in 0..7 {
        out[2 * j] = (c - h * XGK[j], WGK[j] * h);
        out[2 * j + 1] = (c + h * XGK[j], WGK[j] * h);
    }
    out
}

/// Most panels an integral may use; past it the estimate is returned as is
/// (never reached on the tested domain, where 40 suffice).
const MAX_PANELS: usize = 96;

/// ∫ f over the union of the consecutive intervals `[breaks[i], breaks[i+1]]`,
/// refined by bisecting the panel with the largest error estimate until the
/// sum of the estimates is at most `rel_tol` times the integral.
pub(crate) fn integrate(f: impl Fn(f64) -> f64, breaks: &[f64], rel_tol: f64) -> f64 {
    let mut panels = [(0.0f64, 0.0f64, 0.0f64, 0.0f64); MAX_PANELS];
    let mut n = 0;
    for w in breaks.windows(2) {
        if w[1] > w[0] && n < MAX_PANELS {
            let (v, e) = gk15(&f, w[0], w[1]);
            panels[n] = (w[0], w[1], v, e);
            n += 1;
        }
    }
    loop {
        let (total, err) = panels[..n].iter().fold((0.0, 0.0), |(t, e), p| (t + p.2, e + p.3));
        if err <= rel_tol * total.abs() || n + 1 > MAX_PANELS || !total.is_finite() {
            return total;
        }
        let worst = (0..n).fold(0, |w, i| if panels[i].3 > panels[w].3 { i } else { w });
        let (a, b, _, _) = panels[worst];
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            return total;
        }
        let (v1, e1) = gk15(&f, a, m);
        let (v2, e2) = gk15(&f, m, b);
        panels[worst] = (a, m, v1, e1);
        panels[n] = (m, b, v2, e2);
        n += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kronrod_rule_is_exact_to_degree_22_and_gauss_to_13() {
        for deg in 0..=22u32 {
            let exact = if deg % 2 == 1 { 0.0 } else { 2.0 / f64::from(deg + 1) };
            let f = |x: f64| x.powi(deg as i32);
            let (k, _) = gk15(&f, -1.0, 1.0);
            assert!((k - exact).abs() < 1e-15, "Kronrod, degree {deg}: {k} vs {exact}");
            if deg <= 13 {
                let mut g = WG[3] * f(0.0);
                for j in [1usize, 3, 5] {
                    g += WG[j / 2] * (f(XGK[j]) + f(-XGK[j]));
                }
                assert!((g - exact).abs() < 1e-15, "Gauss, degree {deg}: {g} vs {exact}");
            }
        }
    }

    #[test]
    fn adaptive_rule_resolves_a_sharp_peak() {
        // ∫_0^1 exp(-x/1e-3) dx = 1e-3 (1 - e^-1000).
        let v = integrate(|x| (-x / 1e-3).exp(), &[0.0, 1.0], 1e-14);
        assert!((v / 1e-3 - 1.0).abs() < 1e-14, "{v}");
    }
}
