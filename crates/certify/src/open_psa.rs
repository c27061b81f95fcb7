//! The certification's window as a fault tree in the Open-PSA Model Exchange
//! Format (MEF), so that a SCRAM or XFTA model of the whole aircraft
//! function can take fdcert's FDI metrics as basic events.
//!
//! Hu and Seiler's eq. (16), with the common-cause shock of eq. (A2), is the
//! probability of the top event of this tree of independent basic events:
//!
//!   top = C ∨ (P ∧ B) ∨ (¬P ∧ FA ∧ B) ∨ (P ∧ MD ∧ ¬B)
//!
//! with C the shock (only with one), P and B the primary's and the backup's
//! independent failure in the window (q̂1, q̂2), FA the window's false alarm
//! P[T_S <= N | T1 = N+1], and MD the probability that a primary failure in
//! the window is missed for N0 frames, P[M_N]/q̂1 (eq. (9) over q̂1).  The
//! three conjunctions exclude each other, so P(top) = c + (1 − c)(eq. (16)),
//! which is the certification's P_S,N.  FA and MD carry their kind (exact,
//! upper bound, estimate), method and bracket (`lower`, `upper`) as MEF
//! attributes, the upper end as the event's probability; P_S,N is
//! non-decreasing in both, so the tree at the lower ends is P_S,N's lower
//! end and upper bounds stay upper bounds in a larger tree.

use crate::metrics::{Kind, Metric};
use crate::problem::Certification;
use fdcert_gauss::Bracket;
use std::fmt::Write as _;

/// The MEF document of `cert` (UTF-8 XML), its fault tree named `name`.
///
/// The file uses the MEF elements `opsa-mef`, `define-fault-tree`,
/// `define-gate` with `or`/`and`/`not`, `model-data` and
/// `define-basic-event` with `label`, `attributes` and `float`, in the
/// schema's order.  No MEF tool or schema was at hand to check it;
/// tests/open_psa.rs reads it back and evaluates the tree over every state
/// of its basic events.
///
/// # Examples
/// ```
/// # use fdcert_certify::{Actuator, Duplex, FaultSignal, Problem, ResidualModel, Timing, open_psa, worst_case::Options};
/// # use fdcert_linsys::{StateSpace, faer::mat};
/// let residual = StateSpace::new(mat![[0.0]].as_ref(), mat![[0.0, 0.0]].as_ref(), mat![[0.0]].as_ref(),
///     mat![[1.0, 1.0]].as_ref(), 0.01).unwrap();
/// let unit = Actuator { mtbf_hours: 1000.0, weibull_beta: None };
/// let duplex = Duplex { primary: unit, backup: unit, common_cause_mtbf_hours: None,
///     requirement_per_hour: None, inspection_interval_flights: None };
/// let problem = Problem::new(ResidualModel::new(residual, &[]).unwrap(), FaultSignal::Bias(vec![3.5]),
///     Timing { rate_hz: 100.0, hours: 1.0, n0: 20 }, duplex, Options::default()).unwrap();
/// let xml = open_psa(&problem.certify(5.03).unwrap(), "aileron-duplex");
/// assert!(xml.contains("<define-fault-tree name=\"aileron-duplex\">"));
/// ```
///
/// [ref: beyond]
pub fn open_psa(cert: &Certification, name: &str) -> String {
    let (q1, q2) = cert.q_hat;
    let survive = 1.0 - cert.common_cause_hat;
    // P[M_N] from eq. (16)'s third term, (1 − c) P[M_N] (1 − q̂2), over q̂1; 0 where nothing can be missed.
    let given_failure = |missed_term: f64| {
        let total = if survive > 0.0 && q2 < 1.0 { missed_term / survive / (1.0 - q2) } else { 0.0 };
        if q1 > 0.0 { (total / q1).min(1.0) } else { 0.0 }
    };
    let missed_given_failure = given_failure(cert.terms.missed_backup_healthy);
    // The averaged missed detection's bracket: from the lower metrics' term 3, or an exact value's band.
    let md = &cert.metrics.missed_detection;
    let md_lower = match &cert.terms_lower {
        Some(t) => given_failure(t.missed_backup_healthy),
        None => missed_given_failure * (1.0 - md.rel_error),
    };
    let md_upper = if md.kind == Kind::Estimate { 1.0 } else { missed_given_failure * (1.0 + md.rel_error) };
    let md_bracket = Bracket::new(md_lower, md_upper);
    let shock = cert.common_cause_hat > 0.0;
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<opsa-mef>\n");
    let _ = writeln!(x, "  <define-fault-tree name=\"{}\">", escape(name));
    let _ = writeln!(
        x,
        "    <define-gate name=\"system-failure\">\n      <label>{}</label>",
        escape(&format!(
            "duplex actuator system fails within the {}-frame window (Hu & Seiler 2015, eq. (16){}); \
             P = {:e} by fdcert {}",
            cert.frames,
            if shock { " with the common-cause shock of eq. (A2)" } else { "" },
            cert.p_system.value,
            env!("CARGO_PKG_VERSION")
        ))
    );
    x.push_str("      <or>\n");
    if shock {
        x.push_str("        <basic-event name=\"common-cause-shock\"/>\n");
    }
    for gate in ["both-fail", "false-alarm-backup-fails", "missed-detection-backup-healthy"] {
        let _ = writeln!(x, "        <gate name=\"{gate}\"/>");
    }
    x.push_str("      </or>\n    </define-gate>\n");
    let and = |x: &mut String, gate: &str, label: &str, events: &[(&str, bool)]| {
        let _ = writeln!(x, "    <define-gate name=\"{gate}\">\n      <label>{}</label>\n      <and>", escape(label));
        for &(event, negated) in events {
            if negated {
                let _ = writeln!(x, "        <not><basic-event name=\"{event}\"/></not>");
            } else {
                let _ = writeln!(x, "        <basic-event name=\"{event}\"/>");
            }
        }
        x.push_str("      </and>\n    </define-gate>\n");
    };
    and(
        &mut x,
        "both-fail",
        "eq. (16) term 1: both actuators fail",
        &[("primary-fails", false), ("backup-fails", false)],
    );
    and(
        &mut x,
        "false-alarm-backup-fails",
        "eq. (16) term 2: the primary works, a false alarm switches, the backup fails",
        &[("primary-fails", true), ("fdi-false-alarm", false), ("backup-fails", false)],
    );
    and(
        &mut x,
        "missed-detection-backup-healthy",
        "eq. (16) term 3: the primary fails and is missed for N0 frames, the backup works",
        &[("primary-fails", false), ("fdi-missed-detection", false), ("backup-fails", true)],
    );
    x.push_str("  </define-fault-tree>\n  <model-data>\n");
    let event = |x: &mut String, name: &str, label: &str, value: f64, metric: Option<(&Metric, Bracket)>| {
        let _ = writeln!(x, "    <define-basic-event name=\"{name}\">\n      <label>{}</label>", escape(label));
        if let Some((m, b)) = metric {
            let _ = writeln!(
                x,
                "      <attributes>\n        <attribute name=\"kind\" value=\"{}\"/>\n        <attribute name=\"method\" \
                 value=\"{}\"/>\n        <attribute name=\"lower\" value=\"{:e}\"/>\n        <attribute \
                 name=\"upper\" value=\"{:e}\"/>\n      </attributes>",
                m.kind.name(),
                escape(&m.method),
                b.lower(),
                b.upper()
            );
        }
        let _ = writeln!(x, "      <float value=\"{value:e}\"/>\n    </define-basic-event>");
    };
    if shock {
        event(
            &mut x,
            "common-cause-shock",
            "a shock fails both actuators within the window",
            cert.common_cause_hat,
            None,
        );
    }
    event(&mut x, "primary-fails", "the primary actuator fails within the window (q̂1)", q1, None);
    event(&mut x, "backup-fails", "the backup actuator fails within the window (q̂2)", q2, None);
    event(
        &mut x,
        "fdi-false-alarm",
        &format!(
            "the FDI test switches within the window with the primary healthy, P[T_S <= N | T1 = N+1], at H = {:e}",
            cert.threshold
        ),
        cert.metrics.false_alarm.value,
        Some((&cert.metrics.false_alarm, cert.metrics.false_alarm.bracket())),
    );
    event(
        &mut x,
        "fdi-missed-detection",
        &format!(
            "a primary failure within the window is not detected for N0 frames: P[M_N]/q̂1, eq. (9) averaged over the \
             failure frame (the worst frame gives {:e})",
            cert.metrics.missed_detection.value
        ),
        missed_given_failure,
        Some((md, md_bracket)),
    );
    x.push_str("  </model-data>\n</opsa-mef>\n");
    x
}

/// `s` with the five XML special characters escaped.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;").replace('\'', "&apos;")
}
