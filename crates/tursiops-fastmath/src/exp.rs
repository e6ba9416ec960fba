//! The exponential of a non-positive argument (the Wagner function's).

/// `x.exp()` for `x <= 0`, inline and within 2 ulp of it: the libm call it replaces
/// spilled every live vector register of the fin loop around it, twice per pectoral fin.
/// `e^x = 2^n e^r` with `n` the nearest integer to `x / ln 2`
/// ([`round_small`](crate::round_small)), `r = x - n ln 2` in Cody and Waite's two parts
/// (`|r| <= ln 2 / 2`), `e^r` by its Taylor series to `r^13` (truncation below 2e-17), and
/// `2^n` built from its bits.
/// Below -708 (where `2^n` would be subnormal) and for NaN it defers to `f64::exp`.
#[inline]
#[must_use]
pub fn exp_non_positive(x: f64) -> f64 {
    if !(-708.0..=0.0).contains(&x) {
        return x.exp();
    }
    const LN2_HI: f64 = 0.693_147_180_369_123_8; // 0x3fe62e42fee00000
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10; // ln 2 - LN2_HI
    let n = crate::round_small(x * std::f64::consts::LOG2_E);
    let r = (x - n * LN2_HI) - n * LN2_LO;
    // 1/k! for k = 2..=13.
    const F: [f64; 12] = [
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40_320.0,
        1.0 / 362_880.0,
        1.0 / 3_628_800.0,
        1.0 / 39_916_800.0,
        1.0 / 479_001_600.0,
        1.0 / 6_227_020_800.0,
    ];
    // Estrin's scheme on r^2 .. r^13 (a short dependency chain).
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p01 = F[0] + F[1] * r;
    let p23 = F[2] + F[3] * r;
    let p45 = F[4] + F[5] * r;
    let p67 = F[6] + F[7] * r;
    let p89 = F[8] + F[9] * r;
    let p1011 = F[10] + F[11] * r;
    let q0 = p01 + p23 * r2;
    let q1 = p45 + p67 * r2;
    let q2 = p89 + p1011 * r2;
    let tail = q0 + q1 * r4 + q2 * r8;
    let e_r = 1.0 + (r + r2 * tail);
    // n is in -1021..=0 here: 2^n is a normal number.
    let scale = f64::from_bits(((n as i64 + 1023) as u64) << 52);
    e_r * scale
}
