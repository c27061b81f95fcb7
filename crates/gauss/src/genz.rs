//! The bivariate normal upper orthant by Drezner and Wesolowsky's method as
//! refined by A. Genz, "Numerical computation of rectangular bivariate and
//! trivariate normal and t probabilities", Statistics and Computing 14
//! (2004) 251-260 (his Fortran BVNU).  Gauss-Legendre rules of 6, 12 or 20
//! points on Plackett's integral in asin ρ for |ρ| < 0.925, and an
//! asymptotic expansion plus a 20-point correction near |ρ| = 1.
//!
//! Its error is absolute, about 1e-16: the fast path of [`crate::bvn_upper`]
//! where the answer is not small, never the tail path.

use crate::normal::norm_sf;
use std::f64::consts::TAU;

/// Negative-half Gauss-Legendre nodes and weights on [-1, 1] (testdata/gen/quadrature.py).
const GL6: [(f64, f64); 3] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170_36),
    (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (-0.238_619_186_083_196_9, 0.467_913_934_572_691_04),
];
const GL12: [(f64, f64); 6] = [
    (-0.981_560_634_246_719_2, 0.047_175_336_386_511_83),
    (-0.904_117_256_370_474_9, 0.106_939_325_995_318_43),
    (-0.769_902_674_194_304_7, 0.160_078_328_543_346_22),
    (-0.587_317_954_286_617_5, 0.203_167_426_723_065_92),
    (-0.367_831_498_998_180_2, 0.233_492_536_538_354_8),
    (-0.125_233_408_511_468_9, 0.249_147_045_813_402_77),
];
const GL20: [(f64, f64); 10] = [
    (-0.993_128_599_185_094_9, 0.017_614_007_139_152_118),
    (-0.963_971_927_277_913_8, 0.040_601_429_800_386_94),
    (-0.912_234_428_251_326, 0.062_672_048_334_109_07),
    (-0.839_116_971_822_218_8, 0.083_276_741_576_704_75),
    (-0.746_331_906_460_150_8, 0.101_930_119_817_240_44),
    (-0.636_053_680_726_515, 0.118_194_531_961_518_41),
    (-0.510_867_001_950_827_1, 0.131_688_638_449_176_64),
    (-0.373_706_088_715_419_55, 0.142_096_109_318_382_04),
    (-0.227_785_851_141_645_07, 0.149_172_986_472_603_74),
    (-0.076_526_521_133_497_34, 0.152_753_387_130_725_84),
];

/// P(X > h, Y > k) with correlation ρ, |ρ| < 1, absolute error about 1e-16.
pub(crate) fn bvnu(h: f64, k: f64, r: f64) -> f64 {
    let rule: &[(f64, f64)] = if r.abs() < 0.3 {
        &GL6
    } else if r.abs() < 0.75 {
        &GL12
    } else {
        &GL20
    };
    if r.abs() < 0.925 {
        let hk = h * k;
        let hs = 0.5 * (h * h + k * k);
        let asr = r.asin();
        let mut sum = 0.0;
        for &(x, w) in rule {
            for node in [x, -x] {
                let sn = (asr * (node + 1.0) * 0.5).sin();
                sum += w * ((sn * hk - hs) / (1.0 - sn * sn)).exp();
            }
        }
        return sum * asr / (2.0 * TAU) + norm_sf(h) * norm_sf(k);
    }
    let k = if r < 0.0 { -k } else { k };
    let hk = h * k;
    let a_s = (1.0 - r) * (1.0 + r);
    let a = a_s.sqrt();
    let bs = (h - k) * (h - k);
    let c = (4.0 - hk) / 8.0;
    let d = (12.0 - hk) / 16.0;
    let mut bvn = a
        * (-(bs / a_s + hk) * 0.5).exp()
        * (1.0 - c * (bs - a_s) * (1.0 - d * bs / 5.0) / 3.0 + c * d * a_s * a_s / 5.0);
    if hk > -160.0 {
        let b = bs.sqrt();
        bvn -= (-hk * 0.5).exp() * TAU.sqrt() * norm_sf(b / a) * b * (1.0 - c * bs * (1.0 - d * bs / 5.0) / 3.0);
    }
    let half = 0.5 * a;
    for &(x, w) in rule {
        let xs = (half * (x + 1.0)).powi(2);
        let rs = (1.0 - xs).sqrt();
        bvn += half
            * w
            * ((-bs / (2.0 * xs) - hk / (1.0 + rs)).exp() / rs
                - (-(bs / xs + hk) * 0.5).exp() * (1.0 + c * xs * (1.0 + d * xs)));
        let xs = a_s * (1.0 - x).powi(2) / 4.0;
        let rs = (1.0 - xs).sqrt();
        bvn += half
            * w
            * (-(bs / xs + hk) * 0.5).exp()
            * ((-hk * (1.0 - rs) / (2.0 * (1.0 + rs))).exp() / rs - (1.0 + c * xs * (1.0 + d * xs)));
    }
    bvn = -bvn / TAU;
    // For ρ < 0, k has been negated: the limit is P(h < X < -k_original).
    if r > 0.0 { bvn + norm_sf(h.max(k)) } else { -bvn + (norm_sf(h) - norm_sf(k)).max(0.0) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orthant_at_the_origin() {
        for r in [-0.99, -0.9, -0.5, 0.0, 0.2, 0.5, 0.8, 0.93, 0.999] {
            let exact = 0.25 + f64::asin(r) / TAU;
            assert!((bvnu(0.0, 0.0, r) - exact).abs() < 2e-16, "rho = {r}");
        }
    }
}
