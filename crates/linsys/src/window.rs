//! Window matrices of parity relations of order p (seed 003 eqs. (4-4)-(4-7)):
//! stacking p + 1 samples, Y_p(k) = M_p x(k) + N_p U_p(k) + Π_p W_p(k) + V_p(k).

use crate::error::LinsysError;
use crate::matrix::{check, check_square};
use faer::{Mat, MatRef};

/// [C; C A; …; C A^p]: the (p+1)·m × n observability matrix M_p (seed 003 eq. (4-4)).
///
/// # Errors
/// Bad shapes or non-finite entries.
///
/// [ref: seed003 eq. (4-4)]
pub fn observability(a: MatRef<'_, f64>, c: MatRef<'_, f64>, p: usize) -> Result<Mat<f64>, LinsysError> {
    let n = check_square("A", a)?;
    let m = c.nrows();
    check("C", c, m, n)?;
    let mut out = Mat::zeros((p + 1) * m, n);
    let mut cak = c.to_owned();
    for blk in 0..=p {
        for i in 0..m {
            for j in 0..n {
                out[(blk * m + i, j)] = cak[(i, j)];
            }
        }
        cak = &cak * a;
    }
    Ok(out)
}

/// The lower block-Toeplitz matrix with `diag` on the diagonal and C A^{i-j-1} B
/// below it, for `i, j = 0..=p`.
fn toeplitz(a: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>, diag: MatRef<'_, f64>, p: usize) -> Mat<f64> {
    let (m, r) = (c.nrows(), b.ncols());
    // markov[l] = C A^l B.
    let mut markov = Vec::with_capacity(p);
    let mut ab = b.to_owned();
    for _ in 0..p {
        markov.push(c * &ab);
        ab = a * &ab;
    }
    Mat::from_fn((p + 1) * m, (p + 1) * r, |row, col| {
        let (bi, bj) = (row / m, col / r);
        let (i, j) = (row % m, col % r);
        match bi.cmp(&bj) {
            std::cmp::Ordering::Equal => diag[(i, j)],
            std::cmp::Ordering::Greater => markov[bi - bj - 1][(i, j)],
            std::cmp::Ordering::Less => 0.0,
        }
    })
}

/// N_p of seed 003 eq. (4-4): D on the block diagonal, C A^{i-j-1} B below.
///
/// # Errors
/// Bad shapes or non-finite entries.
///
/// [ref: seed003 eq. (4-4)]
pub fn input_toeplitz(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    p: usize,
) -> Result<Mat<f64>, LinsysError> {
    let n = check_square("A", a)?;
    check("B", b, n, b.ncols())?;
    check("C", c, c.nrows(), n)?;
    check("D", d, c.nrows(), b.ncols())?;
    Ok(toeplitz(a, b, c, d, p))
}

/// Π_p of seed 003 eq. (4-4): zero block diagonal, C A^{i-j-1} E below, for
/// process noise entering through E.
///
/// # Errors
/// Bad shapes or non-finite entries.
///
/// [ref: seed003 eq. (4-4)]
pub fn noise_toeplitz(
    a: MatRef<'_, f64>,
    e: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    p: usize,
) -> Result<Mat<f64>, LinsysError> {
    let n = check_square("A", a)?;
    check("E", e, n, e.ncols())?;
    check("C", c, c.nrows(), n)?;
    Ok(toeplitz(a, e, c, Mat::zeros(c.nrows(), e.ncols()).as_ref(), p))
}

/// M̄_p = [[M_p, N_p], [0, I]] of seed 003 eq. (4-7), acting on [x(k); U_p(k)].
///
/// # Errors
/// Bad shapes or non-finite entries.
///
/// [ref: seed003 eq. (4-7)]
pub fn augmented_observability(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    p: usize,
) -> Result<Mat<f64>, LinsysError> {
    let mp = observability(a, c, p)?;
    let np = input_toeplitz(a, b, c, d, p)?;
    let (rows, n, cols) = (mp.nrows(), mp.ncols(), np.ncols());
    Ok(Mat::from_fn(rows + cols, n + cols, |i, j| match (i < rows, j < n) {
        (true, true) => mp[(i, j)],
        (true, false) => np[(i, j - n)],
        (false, true) => 0.0,
        (false, false) => f64::from(u8::from(i - rows == j - n)),
    }))
}
