//! Reading the reference files' matrices (arrays of rows in JSON).

use fdcert_linsys::faer::Mat;
use fdcert_linsys::mat_from_rows;
use serde_json::Value;

pub fn mat(v: &Value) -> Mat<f64> {
    let rows: Vec<Vec<f64>> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())
        .collect();
    mat_from_rows("reference", &rows).unwrap()
}
