//! Shared test helpers: JSON matrices and the committed reference ensemble.
#![allow(dead_code)]

use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::Mat;
use serde_json::Value;

pub fn mat(v: &Value) -> Mat<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(vec_f64).collect();
    Mat::from_fn(rows.len(), rows.first().map_or(0, Vec::len), |i, j| rows[i][j])
}

pub fn vec_f64(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

pub fn model(v: &Value) -> StateSpace {
    let (a, b, c, d) = (mat(&v["a"]), mat(&v["b"]), mat(&v["c"]), mat(&v["d"]));
    StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), 0.02).unwrap()
}

/// max |a − b| / max(max |b|, tiny).
pub fn rel_max_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
    let mut diff = 0.0_f64;
    let mut scale = 0.0_f64;
    for i in 0..a.nrows() {
        for j in 0..a.ncols() {
            diff = diff.max((a[(i, j)] - b[(i, j)]).abs());
            scale = scale.max(b[(i, j)].abs());
        }
    }
    diff / scale.max(1e-300)
}

pub fn reference() -> Value {
    serde_json::from_str(include_str!("../../../../testdata/seed003/parity_reference.json")).unwrap()
}

pub fn f100_nominal() -> StateSpace {
    let v: Value = serde_json::from_str(include_str!("../../../../testdata/f100/model.json")).unwrap();
    model(&v)
}

/// The k-th two-state model with two outputs and one control whose entries
/// are drawn flat: A from a[4k..], B from b[2k..], C from c[4k..], D from
/// d[2k..] (row by row), sample time 0.1 s.
pub fn two_state_model(a: &[f64], b: &[f64], c: &[f64], d: &[f64], k: usize) -> StateSpace {
    StateSpace::new(
        Mat::from_fn(2, 2, |i, j| a[4 * k + 2 * i + j]).as_ref(),
        Mat::from_fn(2, 1, |i, _| b[2 * k + i]).as_ref(),
        Mat::from_fn(2, 2, |i, j| c[4 * k + 2 * i + j]).as_ref(),
        Mat::from_fn(2, 1, |i, _| d[2 * k + i]).as_ref(),
        0.1,
    )
    .unwrap()
}
