//! The drag law's `x^0.6`.

/// `x^0.6` for `x >= 0`, the exponent of the drag law, within 4 ulp of `x.powf(0.6)` and
/// several times cheaper: it inlines, so the drag of every element evaluates side by
/// side, and it has no branch on the common path (the libm `pow` call was 30% of an RK4
/// step).
///
/// With `x = m 2^e`, `m` in `[1, 2)`: `x^0.6 = m^0.6 2^(3e/5)`. `m^0.6` comes from a
/// degree-5 Chebyshev fit on `[1, 2)` (relative error 1.3e-6), refined by one Halley step
/// for `y^5 = m^3` (error cubed, below 1e-17 before rounding);
/// `2^(3e/5) = 2^q 2^(r/5)` with `3e = 5q + r`, tabulated for every exponent (2048
/// entries, built at compile time). Zero, subnormal, infinite, NaN and negative arguments
/// go to `powf`.
#[inline]
#[must_use]
pub fn pow_three_fifths(x: f64) -> f64 {
    if !(f64::MIN_POSITIVE..f64::INFINITY).contains(&x) {
        return x.powf(0.6);
    }
    // Chebyshev fit of m^0.6 on [1, 2] (mpmath chebyfit, 40 digits), highest power first.
    const P: [f64; 6] = [
        0.004_231_688_200_829_546_5,
        -0.040_965_126_058_980_8,
        0.171_702_522_493_944_22,
        -0.430_401_169_167_072_94,
        1.088_296_402_968_893_5,
        0.207_137_062_610_491_5,
    ];
    let bits = x.to_bits();
    let biased = (bits >> 52) & 0x7ff; // e + 1023, in 1..=2046 for normal x
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    // Estrin's scheme: three independent pairs, then two levels (a shorter dependency
    // chain than Horner's five; the step is latency-bound here).
    let m2 = m * m;
    let y01 = P[0] * m + P[1];
    let y23 = P[2] * m + P[3];
    let y45 = P[4] * m + P[5];
    let y = (y01 * m2 + y23) * m2 + y45;
    // Halley's step for y^5 = a: y (2 y^5 + 3 a) / (3 y^5 + 2 a).
    let a = m2 * m;
    let y2 = y * y;
    let y5 = y2 * y2 * y;
    let y = y * ((2.0 * y5 + 3.0 * a) / (3.0 * y5 + 2.0 * a));
    // 2^(3e/5) from the table: one load for the integer division, the remainder's
    // fifth root and the power of two (`biased < 2048`, so no bounds check).
    y * EXPONENT_SCALE[biased as usize]
}

/// `2^(3e/5)` for every biased exponent `e + 1023` of a double, the exponent part of
/// [`pow_three_fifths`]: `2^q 2^(r/5)` with `3e = 5q + r`, `r` in `0..5`. A power of two
/// times `2^(r/5)` is exact, so `y * table[e]` rounds as `(y 2^(r/5)) 2^q` would. The
/// two ends (zero and subnormal, infinity and NaN) never reach the table and hold 0.
const EXPONENT_SCALE: [f64; 2048] = {
    // 2^(r/5), r = 0..4.
    const FIFTHS: [f64; 5] = [
        1.0,
        1.148_698_354_997_035,
        1.319_507_910_772_894_2,
        1.515_716_566_510_398,
        1.741_101_126_592_248_2,
    ];
    let mut table = [0.0; 2048];
    let mut biased = 1;
    while biased < 2047 {
        // 3e = 5q + r with t = 3e + 3070 = 3 biased + 1 >= 4; the biased exponent of 2^q
        // is q + 1023 = t / 5 + 409, in 410..=1637.
        let t: u64 = 3 * biased + 1;
        let (q_biased, r) = (t / 5 + 409, t % 5);
        table[biased as usize] = FIFTHS[r as usize] * f64::from_bits(q_biased << 52);
        biased += 1;
    }
    table
};
