//! # tursiops-fastmath
//!
//! The inline elementary functions of the tursiops step loop, in one place so that the
//! physics crates read as physics: each replaces a libm call on the hot path, is within a
//! few ulp of the standard library where it matters there (tested against it), and defers
//! to the standard library outside its range. Internal to tursiops: the other crates use
//! these, none re-exports them, and their signatures may change.
//!
//! - [`sin_cos`]: joint angles and gait phases (robot kinematics, gaits).
//! - [`round_small`] and [`floor`]: the roundings the reductions and the gait's stroke
//!   clock use.
//! - [`pow_three_fifths`]: the drag law's `x^0.6` (the paper's eq. 32).
//! - [`exp_non_positive`]: the Wagner function's exponentials (eq. 20).

mod exp;
mod power;
mod trig;

pub use exp::exp_non_positive;
pub use power::pow_three_fifths;
pub use trig::{floor, round_small, sin_cos};
