//! `sin` and `cos` together, inline, for the step loop's joint angles and gait phases;
//! the rounding their reduction (and the exponential's) uses, and the floor built on it.

/// pi/2 in three parts for Cody and Waite's argument reduction: the first two have 33
/// significant bits, so `k * PIO2_1` and `k * PIO2_2` are exact for `|k| < 2^20`.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// Beyond this the reduction loses accuracy; the standard library takes over.
const REDUCTION_LIMIT: f64 = 1.0e5;

/// The nearest integer to `x` (ties to even) for `|x| < 2^51`, by adding and subtracting
/// 1.5 * 2^52: two additions, where `f64::round` is a libm call on the baseline x86-64
/// target (it has no SSE4.1 `roundsd`). Callers keep `x` in range; beyond it the result
/// is not rounded.
///
/// ```
/// use tursiops_fastmath::round_small;
/// assert_eq!(round_small(2.4), 2.0);
/// assert_eq!(round_small(-2.6), -3.0);
/// assert_eq!(round_small(2.5), 2.0); // ties to even
/// ```
#[inline]
#[must_use]
pub fn round_small(x: f64) -> f64 {
    const ROUNDER: f64 = 6_755_399_441_055_744.0;
    (x + ROUNDER) - ROUNDER
}

/// `(sin x, cos x)`, within 2 ulp of `f64::sin_cos` wherever it matters here (tested over
/// |x| <= 1e5 and against special values), several times cheaper: Cody and Waite's
/// reduction to `r = x - k pi/2`, `|r| <= pi/4`, then the Taylor series of sin (to r^15)
/// and cos (to r^16), whose truncation errors there are below 5e-17, and the quadrant's
/// signs. Arguments beyond 1e5, infinities and NaN go to `f64::sin_cos`.
///
/// ```
/// let (s, c) = tursiops_fastmath::sin_cos(2.5);
/// assert!((s - 2.5f64.sin()).abs() < 1e-15 && (c - 2.5f64.cos()).abs() < 1e-15);
/// ```
#[inline]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    // NaN is not finite and goes to the standard library.
    if !x.is_finite() || x.abs() > REDUCTION_LIMIT {
        return x.sin_cos();
    }
    // The nearest integer to x 2/pi (|x 2/pi| < 6.4e4 here).
    let k = round_small(x * std::f64::consts::FRAC_2_PI);
    // k PIO2_1 is exact and x - k PIO2_1 loses nothing (Sterbenz); no fused multiply-add,
    // which without a target feature would be a library call.
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    // sin r = r - r^3/3! + ... - r^15/15!; cos r = 1 - r^2/2! + ... + r^16/16!.
    const S: [f64; 7] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
    ];
    const C: [f64; 8] = [
        -0.5,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    let ps = ((((((S[6] * z + S[5]) * z + S[4]) * z + S[3]) * z + S[2]) * z + S[1]) * z) + S[0];
    let pc = (((((((C[7] * z + C[6]) * z + C[5]) * z + C[4]) * z + C[3]) * z + C[2]) * z + C[1])
        * z)
        + C[0];
    let s = r + (r * z) * ps;
    let c = 1.0 + z * pc;
    // The quadrant: x = k pi/2 + r.
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `y.floor()` without the libm call it is on the baseline x86-64 target (no SSE4.1
/// `roundsd`): the nearest integer ([`round_small`]), less one where that
/// rounded up. Exact for |y| < 2^51; beyond, `f64::floor`.
#[inline]
#[must_use]
pub fn floor(y: f64) -> f64 {
    if y.abs() >= 2_251_799_813_685_248.0 || y.is_nan() {
        return y.floor();
    }
    let r = round_small(y);
    if r > y { r - 1.0 } else { r }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        // Error in units of the last place of the larger magnitude (at least that of
        // 2^-53, so that values near zero are judged by absolute error).
        let scale = a.abs().max(b.abs()).max(f64::EPSILON / 2.0);
        (a - b).abs() / (scale * f64::EPSILON)
    }

    #[test]
    fn agrees_with_the_standard_library_within_two_ulps() {
        // A deterministic sweep: dense near zero and the quadrant boundaries, then out
        // to the reduction limit.
        let mut worst = 0.0f64;
        let mut check = |x: f64| {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // Absolute error on the unit circle, in ulps of 1 where the value is small.
            let e = ulps(s, s0)
                .min((s - s0).abs() / f64::EPSILON)
                .max(ulps(c, c0).min((c - c0).abs() / f64::EPSILON));
            assert!(e <= 2.0, "x = {x:e}: ({s:e}, {c:e}) vs ({s0:e}, {c0:e})");
            worst = worst.max(e);
        };
        for i in 0..200_000 {
            let t = i as f64 / 200_000.0;
            check(t * 8.0 - 4.0);
            check((t * 2.0 - 1.0) * 1.0e5);
            check((t - 0.5) * 1.0e3);
            check(t * t * 1.0e-6);
        }
        for k in -50..=50 {
            let b = k as f64 * std::f64::consts::FRAC_PI_4;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                check(b + d);
            }
        }
        assert!(worst > 0.0, "the sweep compared something");
    }

    #[test]
    fn special_values_fall_back_to_the_standard_library() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        let x = 3.0e7;
        assert_eq!(sin_cos(x), x.sin_cos());
        // Odd and even.
        for x in [0.3, 1.7, 2.9, 1000.25] {
            let (s, c) = sin_cos(x);
            let (sn, cn) = sin_cos(-x);
            assert_eq!((s, c), (-sn, cn));
        }
    }

    /// The two-addition floor is `f64::floor` on integers, half-integers, their
    /// neighbours, both signs and the fallback range.
    #[test]
    fn floor_matches_the_standard_library() {
        for k in -3000..=3000 {
            let base = k as f64 * 0.5;
            for y in [
                base,
                base + 1e-12,
                base - 1e-12,
                f64::from_bits(base.to_bits() + 1),
                base + 0.25,
            ] {
                assert_eq!(floor(y), y.floor(), "{y}");
            }
        }
        for y in [0.0, -0.0, 4.5e15, -4.5e15, 1e300, -1e300, f64::INFINITY] {
            assert_eq!(floor(y), y.floor(), "{y}");
        }
        assert!(floor(f64::NAN).is_nan());
    }
}
