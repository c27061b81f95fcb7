//! The linear reduced-order F-100 turbofan engine model of seed 003 (NASA
//! CR-174797), Table 4-1: four states, five controls, five sensors, Δt =
//! 0.02 s, in the report's scaled units, with the element standard deviations
//! of its model uncertainty (the ΔA … ΔD used for robust redundancy).
//!
//! The data are testdata/f100/model.json, extracted from the seed text by
//! testdata/gen/f100.py (which names the lines); Table 4-1 is the canonical
//! copy (docs/papers/seed003.md R19: Fig. C-2 differs in 17 entries by OCR digit
//! confusions, and only Table 4-1's D reproduces the p = 0 parity check of
//! Table 4-2 — tested below).  The file also carries the scale factors of
//! Table 5-1, DESIGN's sample noise and bias sizes (Fig. C-2, R read as
//! [1.96E-06, 6.49E-07, 1.5E-06, 4.86E-07, 1.82E-06]: see [`DesignInputs::r`])
//! and the base points of Table 5-6.
//!
//! The three PLA operating points of Appendix A, Table A-2-1 (continuous-time
//! A and C, printed column by column) are testdata/f100/pla.json; see
//! [`PlaPoint`].

use fdcert_linsys::{LinsysError, StateSpace, expm, faer::Mat, mat_from_rows};
use fdcert_parity::{CheckMethod, DesignOptions, Ensemble, GramMethod, Noise, ParityError, Perturbation};
use serde::Deserialize;

const MODEL_JSON: &str = include_str!("../../../../testdata/f100/model.json");
const PLA_JSON: &str = include_str!("../../../../testdata/f100/pla.json");

/// DESIGN's sample inputs (Fig. C-2), in scaled units.
#[derive(Debug, Clone, Deserialize)]
pub struct DesignInputs {
    /// Diagonal of the white control covariance Q.
    pub q: Vec<f64>,
    /// Diagonal of the sensor-noise covariance R, read [1.96E-06, 6.49E-07, 1.5E-06,
    /// 4.86E-07, 1.82E-06]: R(1), printed 1.94E-04, is its annotation "14 RPM" squared
    /// (13.93 RPM would give 1.94E-06; docs/papers/seed003.md R1); R(5), printed 1.92E-06, is read 1.82E-06 (an
    /// 8/9 OCR confusion).  With these Table 5-5 reproduces to 0.04 % and Table 5-2's
    /// gain to 0.2 % (`cargo xtask reproduce seed003-table5-5 seed003-table5-2`).
    pub r: Vec<f64>,
    /// R as printed (R(1) = 1.94E-04).
    pub r_printed: Vec<f64>,
    /// BFM: bias failure magnitudes (50 rpm, 50 rpm, 3 PSI, 3 PSI, 8 °F, scaled).
    pub bias_sizes: Vec<f64>,
    /// NL.
    pub ensemble_size: usize,
    /// TRUE_MODEL.
    pub true_model: bool,
    /// SEED0 of the VAX generator (not reproducible: docs/papers/seed003.md R8).
    pub seed0_vax: u64,
}

/// The nominal base points and sensor bias sizes of Table 5-6, physical units.
#[derive(Debug, Clone, Deserialize)]
pub struct BasePoints {
    /// X_B⁰.
    pub x: Vec<f64>,
    /// U_B⁰.
    pub u: Vec<f64>,
    /// Y_B⁰.
    pub y: Vec<f64>,
    /// Sensor bias failure magnitudes.
    pub bias_sizes: Vec<f64>,
}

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
    /// S_y of Table 5-1: y_scaled = Y_physical / S_y.
    pub scale_outputs: Vec<f64>,
    /// S_u of Table 5-1: u_scaled = U_physical / S_u.
    pub scale_controls: Vec<f64>,
    /// DESIGN's sample inputs.
    pub design_inputs: DesignInputs,
    /// Table 5-6.
    pub base_points: BasePoints,
}

/// The four matrices of a model as (A, B, C, D).
pub type Matrices = (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>);

impl F100Model {
    /// Table 4-1, as shipped.
    ///
    /// # Panics
    /// Never for the shipped file (a test parses it).
    ///
    /// [ref: seed003 Table 4-1]
    pub fn table_4_1() -> Self {
        serde_json::from_str(MODEL_JSON).expect("testdata/f100/model.json parses (tested)")
    }

    /// The nominal system x⁺ = A x + B u, y = C x + D u, with named signal groups.
    ///
    /// # Errors
    /// Never for the shipped data; shape errors otherwise.
    ///
    /// [ref: seed003 Table 4-1]
    pub fn system(&self) -> Result<StateSpace, LinsysError> {
        let (a, b, c, d) = self.nominal()?;
        StateSpace::new(a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref(), self.dt)
    }

    /// (A, B, C, D) of Table 4-1.
    ///
    /// # Errors
    /// Ragged rows.
    ///
    /// [ref: seed003 Table 4-1]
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
    ///
    /// [ref: seed003 Table 4-1]
    pub fn uncertainty(&self) -> Result<Matrices, LinsysError> {
        Ok((
            mat_from_rows("DEL_A", &self.del_a)?,
            mat_from_rows("DEL_B", &self.del_b)?,
            mat_from_rows("DEL_C", &self.del_c)?,
            mat_from_rows("DEL_D", &self.del_d)?,
        ))
    }
}

impl F100Model {
    /// The element standard deviations as an eq. (C-2) perturbation of the nominal model.
    ///
    /// # Errors
    /// Never for the shipped data.
    ///
    /// [ref: seed003 eq. (C-2)]
    pub fn perturbation(&self) -> Result<Perturbation, ParityError> {
        let (da, db, dc, dd) = self.uncertainty()?;
        Perturbation::new(&self.system()?, da.as_ref(), db.as_ref(), dc.as_ref(), dd.as_ref())
    }

    /// `size` models drawn by eq. (C-2) with `seed` (model 1 nominal when `true_model`).
    ///
    /// # Errors
    /// `size` = 0.
    ///
    /// [ref: seed003 eq. (C-2)]
    pub fn ensemble(&self, size: usize, seed: u64, true_model: bool) -> Result<Ensemble, ParityError> {
        Ensemble::perturbed(&self.system()?, &self.perturbation()?, size, seed, true_model)
    }

    /// DESIGN's settings of Table 4-4: robust detection on the null-space C₀,
    /// orders 0..=`max_order` pooled, one check per sensor and order, Fig. C-2's
    /// noise and bias sizes (Fig. C-2 itself has `max_order` = 0: Table 5-1).
    ///
    /// # Errors
    /// Never for the shipped data.
    ///
    /// [ref: seed003 Table 4-4; seed003 Fig. C-2; seed003 Table 5-1]
    pub fn design_options(&self, max_order: usize) -> Result<DesignOptions, ParityError> {
        Ok(DesignOptions {
            max_order,
            all_orders: true,
            checks: (max_order + 1) * self.outputs.len(),
            gram: GramMethod::NullSpace,
            method: CheckMethod::RobustDetection,
            noise: self.design_noise()?,
            bias_sizes: self.design_inputs.bias_sizes.clone(),
            weighting: None,
        })
    }

    /// DESIGN's Q and R (Fig. C-2, R as read in [`DesignInputs::r`]).
    ///
    /// # Errors
    /// Never for the shipped data.
    ///
    /// [ref: seed003 Fig. C-2]
    pub fn design_noise(&self) -> Result<Noise, ParityError> {
        Noise::diagonal(&self.design_inputs.q, &self.design_inputs.r)
    }
}

/// One operating point of Table A-2-1: the continuous-time Jacobians of the
/// simplified nonlinear F-100 simulation (no controls), PLA 60°, 65° or 70°.
#[derive(Debug, Clone, Deserialize)]
pub struct PlaPoint {
    /// Power lever angle, degrees.
    pub pla_deg: f64,
    a: Vec<Vec<f64>>,
    c: Vec<Vec<f64>>,
}

#[derive(Deserialize)]
struct PlaFile {
    points: Vec<PlaPoint>,
    table_a_2_2: Vec<Vec<f64>>,
}

impl PlaPoint {
    /// The three points of Table A-2-1.
    ///
    /// # Panics
    /// Never for the shipped file (a test parses it).
    ///
    /// [ref: seed003 Table A-2-1]
    pub fn table_a_2_1() -> Vec<PlaPoint> {
        serde_json::from_str::<PlaFile>(PLA_JSON).expect("testdata/f100/pla.json parses (tested)").points
    }

    /// The published parity matrix of Table A-2-2 (rows over [Y(k−2); Y(k−1); Y(k)]).
    /// It has not been reproduced under any reading (docs/papers/seed003.md R21).
    ///
    /// [ref: seed003 Table A-2-2]
    pub fn table_a_2_2() -> Vec<Vec<f64>> {
        serde_json::from_str::<PlaFile>(PLA_JSON).expect("testdata/f100/pla.json parses (tested)").table_a_2_2
    }

    /// (A, C), continuous time.
    ///
    /// # Errors
    /// Ragged rows.
    ///
    /// [ref: seed003 Appendix A]
    pub fn continuous(&self) -> Result<(Mat<f64>, Mat<f64>), LinsysError> {
        Ok((mat_from_rows("A", &self.a)?, mat_from_rows("C", &self.c)?))
    }

    /// The declared discretisation used to regenerate Fig. A-2-3 (Appendix A
    /// gives no sample time): x(k+1) = expm(A Δt) x(k), y = C x, no controls.
    ///
    /// # Errors
    /// A non-positive `dt`.
    ///
    /// [ref: seed003 Fig. A-2-3; seed003 Appendix A]
    pub fn discrete(&self, dt: f64) -> Result<StateSpace, LinsysError> {
        let (a, c) = self.continuous()?;
        let ad = expm((&a * dt).as_ref())?;
        StateSpace::new(ad.as_ref(), Mat::zeros(4, 0).as_ref(), c.as_ref(), Mat::zeros(5, 0).as_ref(), dt)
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
        // The entries docs/papers/seed003.md R19 counts as differing in Fig. C-2 have Table 4-1's values.
        let (a, b, _, d) = m.nominal().unwrap();
        assert_eq!(a[(0, 2)], -7.6181483e-3);
        assert_eq!(b[(2, 2)], -7.8124125e-5);
        assert_eq!(d[(3, 1)], -5.3470520e-1);
        assert_eq!((m.design_inputs.r[0], m.design_inputs.r[4]), (1.96e-6, 1.82e-6));
        assert_eq!(m.scale_outputs[4], 1600.0);
        m.perturbation().unwrap();
        let points = PlaPoint::table_a_2_1();
        assert_eq!(points.iter().map(|p| p.pla_deg).collect::<Vec<_>>(), [60.0, 65.0, 70.0]);
        // The column-major reading: A60 row 1 = [-5.133, 4.750, -0.323, 1.408].
        let (a, _) = points[0].continuous().unwrap();
        assert_eq!((a[(0, 1)], a[(1, 0)]), (4.750, -0.298));
        assert_eq!(points[0].discrete(0.02).unwrap().n_outputs(), 5);
        assert_eq!(PlaPoint::table_a_2_2().len(), 5);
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
