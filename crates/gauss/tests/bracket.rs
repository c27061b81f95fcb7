//! The bracket's ends: in [0, 1], ordered, holding the value, and "not
//! judged" ([0, 1]) where nothing is known.

use fdcert_gauss::{BRACKET_ROUNDING, Bracket};
use proptest::prelude::*;

proptest! {
    #[test]
    fn a_bracket_holds_its_value_and_every_value_within_its_half_width(
        v in 0.0f64..=1.0, hw in 0.0f64..0.5, t in -1.0f64..=1.0, total in 0.0f64..=1.0,
    ) {
        let b = Bracket::around(v, hw);
        prop_assert!(0.0 <= b.lower() && b.lower() <= b.upper() && b.upper() <= 1.0);
        prop_assert!(b.contains(v));
        prop_assert!(b.contains((v + t * hw).clamp(0.0, 1.0)));
        let j = Bracket::around(v * total, hw * total).within(total);
        prop_assert!(j.upper() <= total && j.contains(v * total));
        // P(A | H) = P(A, H) / P(H) for any P(H) in [low, high].
        if total > 1e-3 {
            let c = j.divided_by(total * 0.99, total * 1.01);
            prop_assert!(c.lower() <= c.upper() && c.upper() <= 1.0);
            prop_assert!(c.contains((v * total / (total * 1.005)).min(1.0)), "{c:?}");
        }
    }
}

#[test]
fn nothing_known_is_the_whole_interval() {
    for b in [Bracket::around(f64::NAN, 0.0), Bracket::around(0.5, f64::INFINITY), Bracket::around(0.5, 2.0)] {
        assert_eq!((b.lower(), b.upper()), (0.0, 1.0), "{b:?}");
    }
    let b = Bracket::around(0.2, 0.1).divided_by(0.0, 0.5);
    assert_eq!(b.upper(), 1.0);
    assert!((b.lower() - 0.2).abs() < 1e-12);
    // The rounding allowance: an exact value's bracket is that value to 1e-12.
    let e = Bracket::around(0.25, 0.0);
    assert!((e.lower() - 0.25 * (1.0 - BRACKET_ROUNDING)).abs() < 1e-17, "{e:?}");
    assert!((e.upper() - 0.25 * (1.0 + BRACKET_ROUNDING)).abs() < 1e-17, "{e:?}");
    assert!(e.lower() < 0.25 && e.upper() > 0.25);
}

/// Two bounds make a bracket cut to [0, 1]; a NaN end says nothing on its side,
/// and a lower end above the upper one is lowered to it.
#[test]
fn a_bracket_of_two_bounds() {
    let b = Bracket::new(0.2, 0.3);
    assert_eq!((b.lower(), b.upper()), (0.2, 0.3));
    let nothing = Bracket::new(f64::NAN, f64::NAN);
    assert_eq!((nothing.lower(), nothing.upper()), (0.0, 1.0));
    let cut = Bracket::new(-0.5, 1.5);
    assert_eq!((cut.lower(), cut.upper()), (0.0, 1.0));
    let crossed = Bracket::new(0.4, 0.3);
    assert_eq!((crossed.lower(), crossed.upper()), (0.3, 0.3));
}
