//! The certify chain with an inspection interval: the per-hour probability
//! becomes the average over the interval's flights (fdcert-reliability's
//! latent-backup chain, tested there against mpmath and a frame-by-frame
//! enumeration); here, that the chain is wired to the window analysis.

use fdcert_certify::{Actuator, Duplex, FaultSignal, Kind, Problem, ResidualModel, Timing, worst_case::Options};

mod common;

/// r = n + f, σ = 1, at 100 Hz: Hu & Seiler's static residual.
fn static_residual() -> ResidualModel {
    common::scalar_residual(0.0, [0.0, 0.0], 0.0, [1.0, 1.0])
}

/// A first-order residual r(k+1) = 0.6 r(k) + n: its metrics are exact, and a ramp tabulates M(k).
fn first_order_residual() -> ResidualModel {
    common::scalar_residual(0.6, [1.0, 1.0], 1.0, [0.0, 0.0])
}

fn duplex(inspection: Option<u64>) -> Duplex {
    Duplex {
        primary: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
        backup: Actuator { mtbf_hours: 1000.0, weibull_beta: None },
        common_cause_mtbf_hours: None,
        requirement_per_hour: Some(1e-3),
        inspection_interval_flights: inspection,
    }
}

fn paper(inspection: Option<u64>) -> Problem {
    Problem::new(
        static_residual(),
        FaultSignal::Bias(vec![3.5]),
        Timing { rate_hz: 100.0, hours: 1.0, n0: 20 },
        duplex(inspection),
        Options::default(),
    )
    .unwrap()
}

#[test]
fn one_flight_is_the_window_analysis() {
    let c = paper(Some(1)).certify(5.03).unwrap();
    let t = c.interval.unwrap();
    assert!((t.first_flight / c.p_system.value - 1.0).abs() < 1e-14, "{:e} vs {:e}", t.first_flight, c.p_system.value);
    assert!((c.p_per_hour.value / c.p_system.value - 1.0).abs() < 1e-14);
    assert_eq!(c.objective(), t.average_per_flight);
}

/// The first flight of the chain is eq. (16) again, on every path the window
/// analysis takes: the closed form (static residual), a tabulated M(k) (a
/// ramp into a first-order residual), and a common-cause shock.
#[test]
fn the_first_flight_is_p_s_n_on_every_path() {
    let cases = [
        (static_residual(), FaultSignal::Bias(vec![3.5]), None, 5.03),
        (first_order_residual(), FaultSignal::Ramp(vec![0.05]), Some(20.0), 5.0),
    ];
    for (model, fault, shock, h) in cases {
        let p = Problem::new(
            model,
            fault,
            Timing { rate_hz: 100.0, hours: 0.5, n0: 10 },
            Duplex { common_cause_mtbf_hours: shock, ..duplex(Some(100)) },
            Options::default(),
        )
        .unwrap();
        let c = p.certify(h * p.nominal_sd()).unwrap();
        let t = c.interval.unwrap();
        assert!(
            (t.first_flight / c.p_system.value - 1.0).abs() < 1e-13,
            "{:e} vs {:e}",
            t.first_flight,
            c.p_system.value
        );
        assert!(t.last_flight >= t.first_flight && t.average_per_flight >= t.first_flight);
        assert_eq!(c.p_per_hour.kind, Kind::Exact);
        assert!(c.p_per_hour.rel_error.is_finite() && c.p_per_hour.rel_error < 1e-10);
    }
}

/// Latent backup failures make every false alarm dangerous, so the best
/// threshold rises; at it the interval's average is lower than at the
/// single-flight optimum.
#[test]
fn the_interval_moves_the_best_threshold_up() {
    let (single, interval) = (paper(None).optimize().unwrap(), paper(Some(100)).optimize().unwrap());
    let at_single_optimum = paper(Some(100)).certify(single.at.threshold).unwrap().objective();
    println!(
        "H* single flight {:.4}, over 100 flights {:.4}; average per flight {:.4e} at H* vs {:.4e} at the single-flight H*",
        single.at.threshold,
        interval.at.threshold,
        interval.at.objective(),
        at_single_optimum
    );
    assert!(interval.at.threshold > single.at.threshold + 0.1);
    assert!(interval.at.objective() < at_single_optimum);
}

#[test]
fn bad_inputs_are_named() {
    let mk = |d: Duplex| {
        Problem::new(
            static_residual(),
            FaultSignal::Bias(vec![3.5]),
            Timing { rate_hz: 100.0, hours: 1.0, n0: 20 },
            d,
            Options::default(),
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    assert!(mk(duplex(Some(0))).contains("architecture.inspection_interval_flights"));
    let weibull = Duplex { backup: Actuator { mtbf_hours: 1000.0, weibull_beta: Some(2.0) }, ..duplex(Some(10)) };
    let e = mk(weibull);
    assert!(e.contains("architecture.inspection_interval_flights") && e.contains("geometric"), "{e}");
}

/// Units that never fail within a flight (q underflows to 0): E_M = 0, and its error band is a number, not NaN.
#[test]
fn an_interval_without_failures_has_a_finite_error_band() {
    let never = Actuator { mtbf_hours: 1e308, weibull_beta: None };
    let p = Problem::new(
        static_residual(),
        FaultSignal::Bias(vec![3.5]),
        Timing { rate_hz: 100.0, hours: 1.0, n0: 20 },
        Duplex { primary: never, backup: never, ..duplex(Some(10)) },
        Options::default(),
    )
    .unwrap();
    let c = p.certify(5.0).unwrap();
    assert_eq!(c.p_per_hour.value, 0.0);
    assert!(c.p_per_hour.rel_error.is_finite(), "{}", c.p_per_hour.rel_error);
}
