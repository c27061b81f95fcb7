//! The one-state residual generators and the duplex the integration tests share.
//! Each test binary uses a part of this module.
#![allow(dead_code)]

use fdcert_certify::{Actuator, Duplex, ResidualModel};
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

/// Two actuators of MTBF 1000 h, geometric laws, no common cause, no requirement, no inspection.
pub fn plain_duplex() -> Duplex {
    let actuator = Actuator { mtbf_hours: 1000.0, weibull_beta: None };
    Duplex {
        primary: actuator,
        backup: actuator,
        common_cause_mtbf_hours: None,
        requirement_per_hour: None,
        inspection_interval_flights: None,
    }
}
