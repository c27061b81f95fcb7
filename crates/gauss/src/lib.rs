//! # fdcert-gauss
//!
//! Gaussian probabilities for certification, accurate in relative terms far
//! into the tails, where per-hour requirements such as 1e-9 live.
//!
//! | quantity | functions | seed |
//! |---|---|---|
//! | error function (Cody 1969) | [`erf`], [`erfc`] | 000 |
//! | standard normal | [`norm_pdf`], [`norm_cdf`], [`norm_sf`], [`ln_norm_sf`], [`norm_isf`] | 000, 002 |
//! | threshold-test probabilities | [`prob_outside`], [`prob_inside`], [`prob_outside_batch`], [`prob_inside_batch`], [`threshold_sums`] | 000 eqs. (10)-(11), 002 eqs. (30)-(31) |
//! | bivariate normal | [`bvn_upper`], [`box_escape`], [`box_stay`] | 001 eq. (20) |
//! | runs of exceedances of correlated frames (persistence rules) | [`prob_both_outside`], [`all_outside_bounds`], [`any_outside_upper_bound`] | 000 Sec. V |
//! | three consecutive frames | [`box3_escape`] | 001 Sec. IV-B, ref. \[9\] |
//! | N-frame false-alarm bounds | [`sidak_bound`], [`extended_sidak_bound`], [`third_order_sidak_bound`] | 001 eqs. (19)-(20) |
//! | a lower bound on the N-frame false alarm (first exceedances, Dawson–Sankoff) | [`union_lower_bound`] | beyond the papers (the other side of 001 eq. (20)) |
//! | exact N-frame false alarm of an AR(1) residual | [`ar1_false_alarm`] | 001 (the truth the bounds bound) |
//! | exact missed detection of an AR(1) residual after each failure frame | [`ar1_detection`] | 002 Sec. 2.2, 4.2 (first-order method) |
//! | a probability as the interval that holds it | [`Bracket`] | beyond the papers |
//! | sums of terms of very different sizes (Neumaier) | [`CompensatedSum`], [`compensated_sum`] | beyond the papers |
//!
//! Every function documents its domain and accuracy; `tests/reference.rs`
//! measures the accuracy against mpmath reference values (testdata/gauss/),
//! and docs/accuracy.md lists the measured errors and speeds.
//!
//! The scalar functions follow libm: NaN in, NaN out, no panics.  The bounds,
//! which take user parameters, return [`Result`] with a [`GaussError`] that
//! names the parameter.
//!
//! ```
//! use fdcert_gauss::{extended_sidak_bound, sidak_bound, prob_outside};
//! // One hour at 100 Hz of a unit-variance residual with lag-one correlation 0.99,
//! // threshold 7.7: per-frame false alarm, and the two N-frame bounds.
//! let p1 = prob_outside(7.7, 0.0, 1.0);
//! let sidak = sidak_bound(p1, 360_000).unwrap();
//! let extended = extended_sidak_bound(1.0, 0.99, 7.7, 360_000).unwrap();
//! assert!(extended < sidak);
//! ```

mod ar1;
mod bivariate;
mod bracket;
mod dd;
mod erf;
mod error;
mod exp;
mod genz;
mod interval;
mod lanes;
mod normal;
mod quad;
mod runs;
mod sidak;
mod sum;
mod trivariate;
mod union;

pub use ar1::{Ar1Detection, ar1_detection, ar1_false_alarm};
pub use bivariate::{box_escape, box_stay, bvn_upper};
pub use bracket::{BRACKET_ROUNDING, Bracket};
pub use erf::{erf, erfc};
pub use error::GaussError;
pub use interval::{ThresholdSums, prob_inside, prob_inside_batch, prob_outside, prob_outside_batch, threshold_sums};
pub use normal::{ln_norm_sf, norm_cdf, norm_isf, norm_pdf, norm_sf};
pub use runs::{all_outside_bounds, any_outside_upper_bound, prob_both_outside};
pub use sidak::{extended_sidak_bound, sidak_bound, third_order_sidak_bound};
pub use sum::{CompensatedSum, compensated_sum};
pub use trivariate::box3_escape;
pub use union::union_lower_bound;
