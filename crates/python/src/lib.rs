//! `fdcert._fdcert`, the compiled half of the `fdcert` Python package: each
//! function turns its Python arguments into Rust values, releases the GIL,
//! calls the fdcert crates, and maps their errors to `fdcert.FdcertError`
//! (a `ValueError`) with the message the command line tool prints.  Shapes,
//! broadcasting and the conversion of documents to numpy arrays live in the
//! pure-Python half (python/fdcert/__init__.py).

use fdcert::cli::CliError;
use fdcert::gauss::{self, GaussError};
use fdcert::linsys::faer::Mat;
use fdcert::linsys::{self, LinsysError, StateSpace};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(fdcert, FdcertError, PyValueError, "Bad input to fdcert: the message names the field and the value.");

/// An fdcert error on its way to Python: bad input becomes `FdcertError`, an
/// internal failure `RuntimeError`.
enum Error {
    Input(String),
    Internal(String),
}

impl From<Error> for PyErr {
    fn from(e: Error) -> PyErr {
        match e {
            Error::Input(m) => FdcertError::new_err(m),
            Error::Internal(m) => PyRuntimeError::new_err(m),
        }
    }
}

impl From<GaussError> for Error {
    fn from(e: GaussError) -> Error {
        Error::Input(e.to_string())
    }
}

impl From<LinsysError> for Error {
    fn from(e: LinsysError) -> Error {
        Error::Input(e.to_string())
    }
}

impl From<CliError> for Error {
    fn from(e: CliError) -> Error {
        match e {
            CliError::Input(m) => Error::Input(m),
            CliError::Internal(m) => Error::Internal(m),
        }
    }
}

/// The arguments of an elementwise kernel as slices, each of length 1
/// (broadcast) or of the common length, which is returned.
fn common_length(names: &[&str], args: &[&[f64]]) -> Result<usize, Error> {
    let n = args.iter().map(|a| a.len()).find(|&l| l != 1).unwrap_or(1);
    match names.iter().zip(args).find(|(_, a)| a.len() != 1 && a.len() != n) {
        Some((name, a)) => Err(Error::Input(format!("{name}: {} elements where the others have {n}", a.len()))),
        None => Ok(n),
    }
}

/// Element i of a broadcast argument.
#[inline]
fn at(a: &[f64], i: usize) -> f64 {
    if a.len() == 1 { a[0] } else { a[i] }
}

/// The slice of a contiguous 1-D array (the Python half makes them so).
fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> Result<&'a [f64], Error> {
    a.as_slice().map_err(|_| Error::Input(format!("{name}: not a contiguous float64 array")))
}

/// Defines `fn NAME(py, a, b, …) -> array` mapping `f(a_i, b_i, …)` over broadcast arguments.
macro_rules! elementwise {
    ($(#[$doc:meta])* $name:ident, $f:expr, $($arg:ident),+) => {
        $(#[$doc])*
        #[pyfunction]
        fn $name<'py>(py: Python<'py>, $($arg: PyReadonlyArray1<'py, f64>),+) -> PyResult<Bound<'py, PyArray1<f64>>> {
            $(let $arg = slice(stringify!($arg), &$arg)?;)+
            let n = common_length(&[$(stringify!($arg)),+], &[$($arg),+])?;
            let out: Vec<f64> = py.detach(|| (0..n).map(|i| $f($(at($arg, i)),+)).collect());
            Ok(out.into_pyarray(py))
        }
    };
}

elementwise!(
    /// erf(x), relative error below 1e-15.
    erf, gauss::erf, x
);
elementwise!(
    /// erfc(x), relative error below 1e-15 down to the underflow at x ≈ 26.5.
    erfc, gauss::erfc, x
);
elementwise!(
    /// The standard normal density.
    norm_pdf, gauss::norm_pdf, x
);
elementwise!(
    /// Φ(x), computed on the small side.
    norm_cdf, gauss::norm_cdf, x
);
elementwise!(
    /// Q(x) = 1 - Φ(x), tail-accurate.
    norm_sf, gauss::norm_sf, x
);
elementwise!(
    /// ln Q(x), for every finite x.
    ln_norm_sf, gauss::ln_norm_sf, x
);
elementwise!(
    /// P(|Z| <= eps), Z ~ N(mean, sd²).
    prob_inside_each, gauss::prob_inside, eps, mean, sd
);
elementwise!(
    /// P(|Z| > eps), Z ~ N(mean, sd²).
    prob_outside_each, gauss::prob_outside, eps, mean, sd
);
elementwise!(
    /// P(X > h, Y > k) for a standard bivariate normal with correlation rho.
    bvn_upper, gauss::bvn_upper, h, k, rho
);
elementwise!(
    /// P(|X| <= t, |Y| > t), lag-one correlation rho.
    box_escape, gauss::box_escape, t, rho
);
elementwise!(
    /// P(|X| <= t, |Y| <= t), lag-one correlation rho.
    box_stay, gauss::box_stay, t, rho
);
elementwise!(
    /// P(|X1| <= t, |X2| <= t, |X3| > t), lag-one correlation rho1, lag-two rho2.
    box3_escape, gauss::box3_escape, t, rho1, rho2
);

/// The batch kernels of the fault-chain sums: one threshold and one standard
/// deviation for many means (`prob_outside_batch`, `prob_inside_batch`).
#[pyfunction]
fn interval_batch<'py>(
    py: Python<'py>,
    outside: bool,
    eps: f64,
    mean: PyReadonlyArray1<'py, f64>,
    sd: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let means = slice("mean", &mean)?;
    let out = py.detach(|| {
        let mut out = vec![0.0; means.len()];
        if outside {
            gauss::prob_outside_batch(eps, means, sd, &mut out)?;
        } else {
            gauss::prob_inside_batch(eps, means, sd, &mut out)?;
        }
        Ok::<_, Error>(out)
    })?;
    Ok(out.into_pyarray(py))
}

/// A count of frames from a float: whole and at least 1.
fn frames(name: &str, n: f64) -> Result<u64, Error> {
    if n >= 1.0 && n.fract() == 0.0 && n <= 9.007_199_254_740_992e15 {
        Ok(n as u64)
    } else {
        Err(Error::Input(format!("{name} = {n}: must be a whole number of frames, at least 1")))
    }
}

/// Defines a fallible elementwise kernel whose last argument is a count of frames.
macro_rules! bound {
    ($(#[$doc:meta])* $name:ident, $f:path, $($arg:ident),+) => {
        $(#[$doc])*
        #[pyfunction]
        fn $name<'py>(py: Python<'py>, $($arg: PyReadonlyArray1<'py, f64>,)+ n: PyReadonlyArray1<'py, f64>) -> PyResult<Bound<'py, PyArray1<f64>>> {
            $(let $arg = slice(stringify!($arg), &$arg)?;)+
            let n = slice("n", &n)?;
            let len = common_length(&[$(stringify!($arg),)+ "n"], &[$($arg,)+ n])?;
            let out = py.detach(|| {
                (0..len).map(|i| Ok($f($(at($arg, i),)+ frames("n", at(n, i))?)?)).collect::<Result<Vec<f64>, Error>>()
            })?;
            Ok(out.into_pyarray(py))
        }
    };
}

bound!(
    /// The Sidak bound 1 - (1 - p1)^n on the n-frame false alarm probability.
    sidak_bound, gauss::sidak_bound, p1
);
bound!(
    /// The extended Sidak bound of Hu & Seiler (second order).
    extended_sidak_bound, gauss::extended_sidak_bound, beta0, beta1, threshold
);
bound!(
    /// The third-order extension of the Sidak bound.
    third_order_sidak_bound, gauss::third_order_sidak_bound, beta0, beta1, beta2, threshold
);
bound!(
    /// The exact n-frame false alarm probability of an AR(1) residual.
    ar1_false_alarm, gauss::ar1_false_alarm, beta0, beta1, threshold
);

fn mat(a: &PyReadonlyArray2<'_, f64>) -> Mat<f64> {
    let v = a.as_array();
    Mat::from_fn(v.nrows(), v.ncols(), |i, j| v[[i, j]])
}

fn array<'py>(py: Python<'py>, m: &Mat<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(i, j)| m[(i, j)]).into_pyarray(py)
}

/// X = A X Aᵀ + Q for a Schur-stable A.
#[pyfunction]
fn dlyap<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let (a, q) = (mat(&a), mat(&q));
    let x = py.detach(|| linsys::dlyap(a.as_ref(), q.as_ref())).map_err(Error::from)?;
    Ok(array(py, &x))
}

/// The steady-state Kalman filter of x⁺ = A x + w (cov Q), y = C x + v (cov R).
#[pyfunction]
fn kalman_steady_state<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    c: PyReadonlyArray2<'py, f64>,
    q: PyReadonlyArray2<'py, f64>,
    r: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let (a, c, q, r) = (mat(&a), mat(&c), mat(&q), mat(&r));
    let s = py
        .detach(|| linsys::kalman_steady_state(a.as_ref(), c.as_ref(), q.as_ref(), r.as_ref()))
        .map_err(Error::from)?;
    let d = PyDict::new(py);
    d.set_item("p", array(py, &s.p))?;
    d.set_item("filter_gain", array(py, &s.filter_gain))?;
    d.set_item("predictor_gain", array(py, &s.predictor_gain))?;
    d.set_item("innovation_covariance", array(py, &s.innovation_covariance))?;
    d.set_item("closed_loop_radius", s.closed_loop_radius)?;
    d.set_item("residual", s.residual)?;
    Ok(d)
}

/// The H2 norm of the discrete system (A, B, C, D, dt).
#[pyfunction]
fn h2_norm<'py>(
    py: Python<'py>,
    a: PyReadonlyArray2<'py, f64>,
    b: PyReadonlyArray2<'py, f64>,
    c: PyReadonlyArray2<'py, f64>,
    d: PyReadonlyArray2<'py, f64>,
    dt: f64,
) -> PyResult<f64> {
    let sys = StateSpace::new(mat(&a).as_ref(), mat(&b).as_ref(), mat(&c).as_ref(), mat(&d).as_ref(), dt)
        .map_err(Error::from)?;
    Ok(py.detach(|| linsys::h2_norm(&sys)).map_err(Error::from)?)
}

/// Runs `fdcert ARGS…` and returns its JSON document as text (or None) and
/// the files it wrote; a file argument equal to the name of one of `inputs`
/// is read from that input's JSON text.
#[pyfunction]
fn run(py: Python<'_>, args: Vec<String>, inputs: Vec<(String, String)>) -> PyResult<(Option<String>, Vec<String>)> {
    let doc = py.detach(|| fdcert::cli::document(&args, &inputs)).map_err(Error::from)?;
    let json = doc.json.map(|v| v.to_string());
    Ok((json, doc.written.iter().map(|p| p.display().to_string()).collect()))
}

/// A spec's text (TOML if `name` ends in `.toml`, JSON otherwise) as JSON text,
/// parse errors as the command line reports them.
#[pyfunction]
fn spec_json(name: &str, text: &str) -> PyResult<String> {
    let toml = std::path::Path::new(name).extension().is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    let value: serde_json::Value = fdcert::spec::parse(name, !toml, text).map_err(|e| Error::Input(e.to_string()))?;
    Ok(value.to_string())
}

#[pymodule]
mod _fdcert {
    #[pymodule_export]
    use super::{
        FdcertError, ar1_false_alarm, box_escape, box_stay, box3_escape, bvn_upper, dlyap, erf, erfc,
        extended_sidak_bound, h2_norm, interval_batch, kalman_steady_state, ln_norm_sf, norm_cdf, norm_pdf, norm_sf,
        prob_inside_each, prob_outside_each, run, sidak_bound, spec_json, third_order_sidak_bound,
    };
}
