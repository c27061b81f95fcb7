//! The Open-PSA MEF export read back with an XML parser: the elements the MEF
//! schema defines, every gate and event defined once, and the top event's
//! probability, evaluated over every state of the basic events, equal to the
//! certification's P_S,N (with and without a common-cause shock).

mod common;

use fdcert_certify::{Certification, Duplex, FaultSignal, Kind, Problem, Timing, open_psa, worst_case::Options};
use std::collections::BTreeMap;

fn certification(common_cause: Option<f64>, h: f64) -> Certification {
    certification_of(common::scalar_residual(0.6, [0.8, 0.5], 1.0, [0.0, 0.0]), common_cause, h)
}

fn certification_of(residual: fdcert_certify::ResidualModel, common_cause: Option<f64>, h: f64) -> Certification {
    let duplex = Duplex { common_cause_mtbf_hours: common_cause, ..common::plain_duplex() };
    let problem = Problem::new(
        residual,
        FaultSignal::Bias(vec![3.0]),
        Timing { rate_hz: 100.0, hours: 0.5, n0: 10 },
        duplex,
        Options::default(),
    )
    .unwrap();
    problem.certify(h).unwrap()
}

/// A MEF formula: a basic event, a gate reference, or or/and/not of formulas.
enum Formula {
    Event(String),
    Gate(String),
    Or(Vec<Formula>),
    And(Vec<Formula>),
    Not(Box<Formula>),
}

fn formula(node: roxmltree::Node<'_, '_>) -> Formula {
    let children = || node.children().filter(roxmltree::Node::is_element).map(formula).collect::<Vec<_>>();
    match node.tag_name().name() {
        "basic-event" => Formula::Event(node.attribute("name").unwrap().into()),
        "gate" => Formula::Gate(node.attribute("name").unwrap().into()),
        "or" => Formula::Or(children()),
        "and" => Formula::And(children()),
        "not" => Formula::Not(Box::new(children().pop().unwrap())),
        other => panic!("not a MEF formula element: {other}"),
    }
}

fn holds(f: &Formula, gates: &BTreeMap<String, Formula>, state: &BTreeMap<String, bool>) -> bool {
    match f {
        Formula::Event(e) => state[e],
        Formula::Gate(g) => holds(&gates[g], gates, state),
        Formula::Or(v) => v.iter().any(|f| holds(f, gates, state)),
        Formula::And(v) => v.iter().all(|f| holds(f, gates, state)),
        Formula::Not(f) => !holds(f, gates, state),
    }
}

/// The probability of the first gate, summed over every state of the independent basic events.
fn top_probability(xml: &str) -> (f64, BTreeMap<String, (f64, Option<String>)>) {
    let doc = roxmltree::Document::parse(xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "opsa-mef");
    let tree = root.children().find(|n| n.has_tag_name("define-fault-tree")).expect("a fault tree");
    let mut gates = BTreeMap::new();
    let mut order = Vec::new();
    for g in tree.children().filter(|n| n.has_tag_name("define-gate")) {
        let name = g.attribute("name").unwrap().to_string();
        let body = g.children().filter(|n| n.is_element() && !n.has_tag_name("label")).collect::<Vec<_>>();
        assert_eq!(body.len(), 1, "gate {name}: one formula");
        assert!(gates.insert(name.clone(), formula(body[0])).is_none(), "gate {name} defined twice");
        order.push(name);
    }
    let data = root.children().find(|n| n.has_tag_name("model-data")).expect("model data");
    let mut events = BTreeMap::new();
    for e in data.children().filter(|n| n.has_tag_name("define-basic-event")) {
        let value: f64 =
            e.children().find(|n| n.has_tag_name("float")).unwrap().attribute("value").unwrap().parse().unwrap();
        let kind = e
            .descendants()
            .find(|n| n.has_tag_name("attribute") && n.attribute("name") == Some("kind"))
            .map(|n| n.attribute("value").unwrap().to_string());
        assert!(e.children().any(|n| n.has_tag_name("label")), "every event is labelled");
        assert!(events.insert(e.attribute("name").unwrap().to_string(), (value, kind)).is_none());
    }
    let names: Vec<&String> = events.keys().collect();
    let mut total = 0.0;
    for bits in 0..1u32 << names.len() {
        let state: BTreeMap<String, bool> =
            names.iter().enumerate().map(|(i, n)| ((*n).clone(), bits >> i & 1 == 1)).collect();
        if holds(&gates[&order[0]], &gates, &state) {
            total += names.iter().map(|n| if state[*n] { events[*n].0 } else { 1.0 - events[*n].0 }).product::<f64>();
        }
    }
    (total, events)
}

#[test]
fn the_tree_is_eq_16_with_and_without_a_common_cause_shock() {
    for (shock, h) in [(None, 3.2), (Some(2e5), 3.2), (None, 2.0)] {
        let cert = certification(shock, h);
        let xml = open_psa(&cert, "duplex");
        let (p, events) = top_probability(&xml);
        let want = cert.p_system.value;
        assert!((p / want - 1.0).abs() < 1e-12, "shock {shock:?}, H {h}: tree {p:e} vs P_S,N {want:e}");
        assert_eq!(events.contains_key("common-cause-shock"), shock.is_some());
        assert_eq!(events["fdi-false-alarm"].0, cert.metrics.false_alarm.value);
        assert_eq!(events["fdi-false-alarm"].1.as_deref(), Some(cert.metrics.false_alarm.kind.name()));
        assert_eq!(events["fdi-missed-detection"].1.as_deref(), Some(Kind::Exact.name()));
        // The missed detection averaged over the failure frame is at most the worst frame's.
        assert!(events["fdi-missed-detection"].0 <= cert.metrics.missed_detection.value * (1.0 + 1e-12));
    }
}

#[test]
fn names_are_escaped() {
    let cert = certification(None, 3.2);
    let xml = open_psa(&cert, "a <b> & \"c\"");
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let tree = doc.root_element().children().find(|n| n.has_tag_name("define-fault-tree")).unwrap();
    assert_eq!(tree.attribute("name"), Some("a <b> & \"c\""));
}

/// The events' `lower` and `upper` attributes, and the tree with every FDI
/// event at its lower end: P_S,N's lower end (a general residual, whose
/// metrics are brackets), with and without a shock.
#[test]
fn the_events_carry_their_brackets_and_the_tree_at_the_lower_ends_is_p_systems_lower_end() {
    // Direct noise makes the residual general: both metrics are bounds with lower ends.
    let general = common::scalar_residual(0.6, [0.8, 0.5], 1.0, [0.4, 0.0]);
    for shock in [None, Some(2e5)] {
        let cert = certification_of(general.clone(), shock, 3.0);
        assert_eq!(cert.p_system.kind, Kind::UpperBound);
        let xml = open_psa(&cert, "duplex");
        let attribute = |event: &str, name: &str| -> f64 {
            let doc = roxmltree::Document::parse(&xml).unwrap();
            let e = doc
                .descendants()
                .find(|n| n.has_tag_name("define-basic-event") && n.attribute("name") == Some(event))
                .unwrap();
            let a = e.descendants().find(|n| n.has_tag_name("attribute") && n.attribute("name") == Some(name)).unwrap();
            a.attribute("value").unwrap().parse().unwrap()
        };
        let mut lowered = xml.clone();
        for event in ["fdi-false-alarm", "fdi-missed-detection"] {
            let (lower, upper) = (attribute(event, "lower"), attribute(event, "upper"));
            let (_, events) = top_probability(&xml);
            let value = events[event].0;
            assert!(lower <= value && value <= upper && lower > 0.0, "{event}: {lower:e} {value:e} {upper:e}");
            lowered =
                lowered.replace(&format!("<float value=\"{value:e}\"/>"), &format!("<float value=\"{lower:e}\"/>"));
        }
        let (p_low, _) = top_probability(&lowered);
        let want = cert.p_system.bracket().lower();
        assert!((p_low / want - 1.0).abs() < 1e-9, "shock {shock:?}: tree at the lower ends {p_low:e} vs {want:e}");
    }
}
