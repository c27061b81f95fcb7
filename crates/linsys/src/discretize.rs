//! Zero-order-hold discretization of continuous-time systems, and the
//! discrete covariance of continuous white noise (Van Loan 1978).

use crate::error::LinsysError;
use crate::matrix::{check, check_square, norm_1};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

/// Coefficients of the [13/13] Padé approximant of exp (Higham 2005, Table 10.4).
const PADE13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];
/// The 1-norm to which M is scaled before the [13/13] Padé approximant.
/// Higham's θ13 = 5.37 minimises the cost, but near it the denominator
/// cancels (by e^‖M‖ ≈ 200 for a positive eigenvalue); at 1 the approximant
/// is exact to rounding and the few extra squarings cost little.
const SCALED_NORM: f64 = 1.0;

/// The matrix exponential e^M by scaling and squaring with the [13/13] Padé
/// approximant (Higham, SIAM J. Matrix Anal. Appl. 26 (2005) 1179-1193).
///
/// # Errors
/// A non-square or non-finite M.
///
/// # Accuracy
/// Normwise relative error below 1e-15·(1 + ‖M‖₁) (measured: at most 4 ulp
/// times (1 + ‖M‖₁)), the conditioning of exp at a rounded argument (tests: 4e-16 against scipy.linalg.expm on the reference
/// systems; elementwise against `f64::exp` for diagonal M in tests/properties.rs).
///
/// [ref: support]
pub fn expm(m: MatRef<'_, f64>) -> Result<Mat<f64>, LinsysError> {
    let n = check_square("M", m)?;
    let norm = norm_1(m);
    let s = if norm > SCALED_NORM { (norm / SCALED_NORM).log2().ceil() as i32 } else { 0 };
    let a = m * faer::Scale(0.5f64.powi(s));
    let eye = Mat::<f64>::identity(n, n);
    let a2 = &a * &a;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let b = &PADE13;
    let u_inner = &a6 * (&a6 * faer::Scale(b[13]) + &a4 * faer::Scale(b[11]) + &a2 * faer::Scale(b[9]))
        + &a6 * faer::Scale(b[7])
        + &a4 * faer::Scale(b[5])
        + &a2 * faer::Scale(b[3])
        + &eye * faer::Scale(b[1]);
    let u = &a * &u_inner;
    let v = &a6 * (&a6 * faer::Scale(b[12]) + &a4 * faer::Scale(b[10]) + &a2 * faer::Scale(b[8]))
        + &a6 * faer::Scale(b[6])
        + &a4 * faer::Scale(b[4])
        + &a2 * faer::Scale(b[2])
        + &eye * faer::Scale(b[0]);
    let num = &v + &u;
    let den = &v - &u;
    let mut r = den.partial_piv_lu().solve(&num);
    for _ in 0..s {
        r = &r * &r;
    }
    Ok(r)
}

/// Zero-order-hold discretization of ẋ = A x + B u with sample time dt:
/// `A_d = e^{A dt}`, `B_d = ∫₀^dt e^{Aτ} dτ B`, both read off
/// `exp([[A, B], [0, 0]] dt)`.
///
/// # Errors
/// Bad shapes, non-finite entries, or a non-positive `dt`.
///
/// # Examples
/// ```
/// use fdcert_linsys::{c2d_zoh, faer::mat};
/// let (ad, bd) = c2d_zoh(mat![[-2.0]].as_ref(), mat![[1.0]].as_ref(), 0.1).unwrap();
/// assert!((ad[(0, 0)] - (-0.2f64).exp()).abs() < 1e-15);
/// assert!((bd[(0, 0)] - (1.0 - (-0.2f64).exp()) / 2.0).abs() < 1e-15);
/// ```
///
/// [ref: support]
pub fn c2d_zoh(a: MatRef<'_, f64>, b: MatRef<'_, f64>, dt: f64) -> Result<(Mat<f64>, Mat<f64>), LinsysError> {
    let n = check_square("A", a)?;
    let m = b.ncols();
    check("B", b, n, m)?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(LinsysError::InvalidParameter { name: "dt", value: dt, expected: "positive and finite" });
    }
    let aug = Mat::from_fn(n + m, n + m, |i, j| {
        if i < n && j < n {
            a[(i, j)] * dt
        } else if i < n {
            b[(i, j - n)] * dt
        } else {
            0.0
        }
    });
    let e = expm(aug.as_ref())?;
    let ad = Mat::from_fn(n, n, |i, j| e[(i, j)]);
    let bd = Mat::from_fn(n, m, |i, j| e[(i, n + j)]);
    Ok((ad, bd))
}

/// The discrete covariance `Q_d = ∫₀^dt e^{Aτ} G Q_c Gᵀ e^{Aᵀτ} dτ` of continuous
/// white noise G w (intensity Q_c) over one sample, with `A_d = e^{A dt}`, by
/// Van Loan's method: `exp([[-A, G Q_c Gᵀ], [0, Aᵀ]] dt) = [[·, F12], [0, F22]]`,
/// `A_d = F22ᵀ`, `Q_d = F22ᵀ F12`.
///
/// # Errors
/// Bad shapes, non-finite entries, or a non-positive `dt`.
///
/// [ref: support]
pub fn van_loan(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q_c: MatRef<'_, f64>,
    dt: f64,
) -> Result<(Mat<f64>, Mat<f64>), LinsysError> {
    let n = check_square("A", a)?;
    check("G", g, n, g.ncols())?;
    check("Q_c", q_c, g.ncols(), g.ncols())?;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(LinsysError::InvalidParameter { name: "dt", value: dt, expected: "positive and finite" });
    }
    let w = g * q_c * g.transpose();
    let big = Mat::from_fn(2 * n, 2 * n, |i, j| {
        dt * match (i < n, j < n) {
            (true, true) => -a[(i, j)],
            (true, false) => w[(i, j - n)],
            (false, false) => a[(j - n, i - n)],
            (false, true) => 0.0,
        }
    });
    let e = expm(big.as_ref())?;
    let f12 = Mat::from_fn(n, n, |i, j| e[(i, n + j)]);
    let f22t = Mat::from_fn(n, n, |i, j| e[(n + j, n + i)]);
    let qd = &f22t * &f12;
    let qd = Mat::from_fn(n, n, |i, j| 0.5 * (qd[(i, j)] + qd[(j, i)]));
    Ok((f22t, qd))
}
