//! The linear reduced-order F-100 turbofan engine model of seed 003 (NASA
//! CR-174797), Table 4-1: four states, five controls, five sensors, Δt =
//! 0.02 s, in the report's scaled units, with the element standard deviations
//! of its model uncertainty (the ΔA … ΔD used for robust redundancy).
//!
//! The data are testdata/f100/model.json, extracted from the seed text by
//! testdata/gen/f100.py (which names the lines); Table 4-1 is the canonical
//! copy (NOTES-003 4.2: Fig. C-2 differs in 17 entries by OCR digit
//! confusions, and only Table 4-1's D reproduces the p = 0 parity check of
//! Table 4-2 — tested below).

use fdcert_linsys::{LinsysError, StateSpace, faer::Mat, mat_from_rows};
use serde::Deserialize;

const MODEL_JSON: &str = include_str!("../../../../testdata/f100/model.json");

/// The F-100 model: nominal matrices, their element standard deviations and the signal names.
#[derive(Debug, Clone, Deserialize)]
pub struct F100Model {
    /// Sample time, s.
    pub dt: f64,
    /// State names (N1, N2, Tt4, Tt4.5).
    pub states: Vec<String>,
    /// Control names (WF, AJ, FGV, SVA, BLC).
    pub controls: Vec<String>,
    /// Sensor names (N1, N2, PT4, PT6, FTIT).
    pub outputs: Vec<String>,
    a: Vec<Vec<f64>>,
    b: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
    d: Vec<Vec<f64>>,
    del_a: Vec<Vec<f64>>,
    del_b: Vec<Vec<f64>>,
    del_c: Vec<Vec<f64>>,
    del_d: Vec<Vec<f64>>,
}

/// The four matrices of a model as (A, B, C, D).
pub type Matrices = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

impl F100Model {
    /// Table 4-1, as shipped.
    ///
    /// # Panics
    /// Never for the shipped file (a test parses it).
    pub fn table_4_1() -> Self {
        serde_json::from_str(MODEL_JSON).expect("testdata/f100/model.json parses (tested)")
    }

    /// The nominal system x⁺ = A x + B u, y = C x + D u, with named signal groups.
    ///
    /// # Errors
    /// Never for the shipped data; shape errors otherwise.
    pub fn system(&self) -> Result<StateSpace, LinsysError> {
        let (a, b, c, d) = self.nominal()?;
        StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)
    }

    /// (A, B, C, D) of Table 4-1.
    ///
    /// # Errors
    /// Ragged rows.
    pub fn nominal(&self) -> Result<Matrices, LinsysError> {
        Ok((
            mat_from_rows("A", &self.a)?,
            mat_from_rows("B", &self.b)?,
            mat_from_rows("C", &self.c)?,
            mat_from_rows("D", &self.d)?,
        ))
    }

    /// The element standard deviations (ΔA, ΔB, ΔC, ΔD) of Table 4-1.
    ///
    /// # Errors
    /// Ragged rows.
    pub fn uncertainty(&self) -> Result<Matrices, LinsysError> {
        Ok((
            mat_from_rows("DEL_A", &self.del_a)?,
            mat_from_rows("DEL_B", &self.del_b)?,
            mat_from_rows("DEL_C", &self.del_c)?,
            mat_from_rows("DEL_D", &self.del_d)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_and_names() {
        let m = F100Model::table_4_1();
        let sys = m.system().unwrap();
        assert_eq!((sys.n_states(), sys.n_inputs(), sys.n_outputs()), (4, 5, 5));
        assert_eq!(m.controls, ["WF", "AJ", "FGV", "SVA", "BLC"]);
        let (da, _, dc, _) = m.uncertainty().unwrap();
        assert_eq!((da.nrows(), dc.nrows()), (4, 5));
        // The entries NOTES-003 4.2 lists as differing in Fig. C-2 have Table 4-1's values.
        let (a, b, _, d) = m.nominal().unwrap();
        assert_eq!(a[(0, 2)], -7.6181483e-3);
        assert_eq!(b[(2, 2)], -7.8124125e-5);
        assert_eq!(d[(3, 1)], -5.3470520e-1);
    }

    #[test]
    fn the_p0_parity_check_of_table_4_2() {
        // p = 0: w_y ⟂ the columns of C (one direction, as C has rank 4) and
        // w_u = -Dᵀ w_y, normalised over all ten coefficients.
        let m = F100Model::table_4_1();
        let (_, _, c, d) = m.nominal().unwrap();
        let svd = c.transpose().svd().unwrap();
        let v = svd.V();
        let wy: Vec<f64> = (0..5).map(|i| v[(i, 4)]).collect();
        let wu: Vec<f64> = (0..5).map(|j| -(0..5).map(|i| d[(i, j)] * wy[i]).sum::<f64>()).collect();
        let mut w: Vec<f64> = wy.into_iter().chain(wu).collect();
        let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
        let printed = [-0.0863, 0.4048, -0.4662, 0.3119, 0.0035, 0.0682, -0.0311, 0.0005, 0.0021, -0.7131];
        let sign = if w.iter().zip(&printed).map(|(a, b)| a * b).sum::<f64>() < 0.0 { -1.0 } else { 1.0 };
        w.iter_mut().for_each(|x| *x *= sign / norm);
        for (i, (got, want)) in w.iter().zip(printed).enumerate() {
            // Printed to 4 decimals: half a unit of the last digit.
            assert!((got - want).abs() <= 5e-5, "coefficient {i}: {got:.6} vs printed {want}");
        }
    }
}
