//! The one-state residual generators the integration tests share.

use fdcert_certify::ResidualModel;
use fdcert_linsys::StateSpace;
use fdcert_linsys::faer::mat;

/// x⁺ = a x + b [n; f], r = c x + d [n; f] at 100 Hz: one unit white noise
/// input n, the fault f last.
pub fn scalar_residual(a: f64, b: [f64; 2], c: f64, d: [f64; 2]) -> ResidualModel {
    let m = StateSpace::new(
        mat![[a]].as_ref(),
        mat![[b[0], b[1]]].as_ref(),
        mat![[c]].as_ref(),
        mat![[d[0], d[1]]].as_ref(),
        0.01,
    )
    .unwrap();
    ResidualModel::new(m, &[]).unwrap()
}
