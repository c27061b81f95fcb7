//! What the seed 003 items share: the published tables (testdata/seed003/
//! published.json, extracted from the seed text by testdata/gen/
//! seed003_tables.py), the F-100 model, and Table 5-2's printed gain.

use fdcert::examples::f100::F100Model;
use fdcert::linsys::faer::Mat;
use serde_json::Value;
use std::sync::OnceLock;

const PUBLISHED: &str = include_str!("../../testdata/seed003/published.json");

/// The published tables.
pub fn published() -> &'static Value {
    static P: OnceLock<Value> = OnceLock::new();
    P.get_or_init(|| serde_json::from_str(PUBLISHED).expect("testdata/seed003/published.json parses"))
}

/// A JSON array of numbers.
pub fn f64s(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// Table 4-1's model.
pub fn model() -> &'static F100Model {
    static M: OnceLock<F100Model> = OnceLock::new();
    M.get_or_init(F100Model::table_4_1)
}

/// Table 5-2's measurement-update gain as printed.
pub fn printed_gain() -> Mat<f64> {
    let rows: Vec<Vec<f64>> = published()["table_5_2"]["k"].as_array().expect("rows").iter().map(f64s).collect();
    Mat::from_fn(4, 5, |i, j| rows[i][j])
}
