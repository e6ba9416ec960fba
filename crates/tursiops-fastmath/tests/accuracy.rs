//! The kernels against the standard library.

use tursiops_fastmath::{exp_non_positive, pow_three_fifths};

/// The drag law's `x^0.6` kernel against libm's `powf` over the whole normal range, every
/// exponent residue `3e mod 5`, both ends of the mantissa interval, and the special values
/// it hands to `powf`. The double `0.6` is 2.2e-17 short of 3/5, so `powf(0.6)` itself
/// departs from `x^(3/5)` by `2.2e-17 |ln x|` (1.6e-14 at the smallest normal); the bound
/// allows for that and for 4 ulp more.
#[test]
fn three_fifths_power_matches_libm_to_a_few_ulp() {
    let mut worst = 0.0f64;
    let mut x = f64::MIN_POSITIVE;
    while x < 1e300 {
        for m in [1.0, 1.0 + 1e-15, 1.2345, 1.5, 1.7777, 2.0 - 1e-15] {
            let xi = x * m;
            let rel = (pow_three_fifths(xi) / xi.powf(0.6) - 1.0).abs();
            worst = worst.max(rel / (4.0 * f64::EPSILON + 2.3e-17 * xi.ln().abs()));
        }
        x *= 1.9;
    }
    assert!(worst < 1.0, "worst error {worst} of the bound");
    assert_eq!(pow_three_fifths(0.0), 0.0);
    assert!((pow_three_fifths(1.0) - 1.0).abs() <= f64::EPSILON);
    assert_eq!(pow_three_fifths(f64::INFINITY), f64::INFINITY);
    assert!(pow_three_fifths(f64::NAN).is_nan());
    assert!(pow_three_fifths(-1.0).is_nan());
    let sub = 1e-310;
    assert_eq!(pow_three_fifths(sub), sub.powf(0.6));
}

/// The Wagner factor's inline `exp` against libm's over its whole range, at the edges of
/// the reduction (half-integer multiples of ln 2) and the special values it defers.
#[test]
fn inline_exp_matches_libm_within_two_ulp() {
    let check = |x: f64| {
        let (got, want) = (exp_non_positive(x), x.exp());
        let ulp = (want.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
        assert!(
            (got - want).abs() <= 2.0 * ulp,
            "x = {x:e}: {got:e} vs {want:e}"
        );
    };
    let mut x = 0.0;
    while x > -750.0 {
        check(x);
        x -= 0.000_731;
    }
    for k in 0..1100 {
        let edge = -(k as f64 + 0.5) * std::f64::consts::LN_2;
        for d in [-1e-12, 0.0, 1e-12] {
            check(edge + d);
        }
    }
    for x in [
        -0.0,
        -1e-300,
        -5e-324,
        -708.0,
        -708.4,
        -745.2,
        -1e10,
        f64::NEG_INFINITY,
    ] {
        check(x);
    }
    assert!(exp_non_positive(f64::NAN).is_nan());
    assert_eq!(exp_non_positive(1.5), 1.5f64.exp());
}
