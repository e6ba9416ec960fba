//! The step loop's force kernels: the same laws as the theories' modules, arranged for
//! speed, in one private place so that the physics modules read as physics. Each kernel
//! has a reference in its theory's module, element by element, that it is tested against
//! to 1e-12 relative (`quasi_steady`'s `kernel_tests`, on random states and options).
//!
//! # Blade elements of a plate-law fin
//!
//! [`plate_strips`] evaluates the `n` blade elements of one fin
//! (`QuasiSteady::blade_elements`) under the plate law with the chordwise inflow. A strip
//! `j` sits at the offset `s_j L e_s` from the centroid (`s_j = (j + 1/2)/n - 1/2`, `L` the
//! span, `e_s` the spanwise axis), so its velocity through the water is linear in `s_j`:
//! `V_j = V_c + s_j L (Omega x e_s)`, with `Omega` the body's angular velocity plus the
//! fin's. In the fin's axes (normal `n`, chord `t`, span `e_s`) every strip therefore needs
//! three scalars, `u_n + s_j d_n`, `u_t + s_j d_t` and `u_s + s_j d_s`, instead of the
//! vectors, cross products and moment arms of the scalar loop. The strips' forces are
//! summed as `(sum F_n, sum F_t, sum F_s, sum s F_n, sum s F_t)` per part (lift, drag,
//! pressure), from which one wrench per part follows: the force
//! `n sum F_n + t sum F_t + e_s sum F_s` at the centroid, plus the couple
//! `L (sum s F_n (e_s x n) + sum s F_t (e_s x t))` of the strips' offsets.
//!
//! Per strip that leaves the laws themselves: two square roots, the drag law's
//! `pow_three_fifths`, and on a pectoral fin the Wagner factor's two exponentials.

use tursiops_fastmath::pow_three_fifths;
use tursiops_robot::Vec3;

use crate::force_model::Wrench;
use crate::quasi_steady::wagner_factor;

/// Everything [`plate_strips`] needs of one fin, its model options and its motion.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PlateFin {
    /// The fin's axes: unit normal, unit chord (towards the leading edge), unit span.
    pub normal: Vec3,
    pub chord: Vec3,
    pub span: Vec3,
    /// The centroid's position relative to the centre of mass, m.
    pub centroid: Vec3,
    /// The centroid's velocity through the water, m/s.
    pub velocity: Vec3,
    /// The body's angular velocity plus the fin's own, rad/s.
    pub omega: Vec3,
    /// The span L, m.
    pub span_m: f64,
    /// Number of strips, at least one.
    pub strips: usize,
    /// A strip's `1/2 rho S / n` and its drag law's factor (times the model's drag scale).
    pub half_rho_area: f64,
    pub drag: f64,
    /// Whether the section drag sees the chordwise inflow only (else the whole velocity).
    pub chordwise_drag: bool,
    /// `2 pi AR / (AR + 2)`: the circulatory slope before the Wagner growth.
    pub slope: f64,
    /// The Wagner growth's factor of `|U| t_stroke` (0: no growth, the slope as it is).
    pub wagner_per_m: f64,
    /// Time since the stroke began, s.
    pub stroke_time_s: f64,
    /// The broadside normal-force coefficient C_N90 and the leading-edge suction eta.
    pub normal_force: f64,
    pub suction: f64,
    /// The normal velocity the circulation sees is `u_n - circulation_offset` (a quarter
    /// chord's rotation with rotational circulation; 0 without).
    pub circulation_offset: f64,
    /// Induced drag: `1 / (pi AR e)` (0: none).
    pub induced: f64,
    /// Skin friction of both faces, `2 C_f` (0: none).
    pub friction: f64,
    /// The pressure law on the fluke: 0 none, 1 `-q |V| u_n` (cosine), 2 `-q |V|^2 sgn u_n`.
    pub pressure: u8,
}

/// The strips' sums of one part in the fin's axes: `[F_n, F_t, F_s, s F_n, s F_t]`.
type Sums = [f64; 5];

/// Lift, drag and pressure of the `n` strips of `fin` (see the module documentation), as
/// three wrenches about the centre of mass.
#[inline]
pub(crate) fn plate_strips(fin: &PlateFin) -> [Wrench; 3] {
    let n = fin.strips.max(1);
    let inv_n = 1.0 / n as f64;
    let d = fin.omega.cross(&fin.span) * fin.span_m;
    let (un0, ut0, us0) = (
        fin.normal.dot(&fin.velocity),
        fin.chord.dot(&fin.velocity),
        fin.span.dot(&fin.velocity),
    );
    let (dn, dt, ds) = (fin.normal.dot(&d), fin.chord.dot(&d), fin.span.dot(&d));
    let mut lift: Sums = [0.0; 5];
    let mut drag: Sums = [0.0; 5];
    let mut pressure: Sums = [0.0; 5];
    for j in 0..n {
        let s = (j as f64 + 0.5) * inv_n - 0.5;
        let f = strip(fin, un0 + s * dn, ut0 + s * dt, us0 + s * ds);
        add(&mut lift, s, f[0], f[1], 0.0);
        add(&mut drag, s, f[2], f[3], f[4]);
        add(&mut pressure, s, f[5], 0.0, 0.0);
    }
    [
        wrench(fin, &lift),
        wrench(fin, &drag),
        wrench(fin, &pressure),
    ]
}

#[inline(always)]
fn add(sums: &mut Sums, s: f64, fn_: f64, ft: f64, fs: f64) {
    sums[0] += fn_;
    sums[1] += ft;
    sums[2] += fs;
    sums[3] += s * fn_;
    sums[4] += s * ft;
}

/// The wrench about the centre of mass of one part's sums.
#[inline(always)]
fn wrench(fin: &PlateFin, sums: &Sums) -> Wrench {
    let force = fin.normal * sums[0] + fin.chord * sums[1] + fin.span * sums[2];
    let couple =
        (fin.span.cross(&fin.normal) * sums[3] + fin.span.cross(&fin.chord) * sums[4]) * fin.span_m;
    let mut w = Wrench::at_point(force, fin.centroid);
    w.torque += couple;
    w
}

/// One strip's `[lift_n, lift_t, drag_n, drag_t, drag_s, pressure_n]` at the velocity
/// components `(un, ut, us)`: the laws of `QuasiSteady::fin` and `QuasiSteady::plate`.
#[inline(always)]
fn strip(fin: &PlateFin, un: f64, ut: f64, us: f64) -> [f64; 6] {
    let h = fin.half_rho_area;
    let u2 = un * un + ut * ut;
    let speed2 = u2 + us * us;
    let speed = speed2.sqrt();
    let u = u2.sqrt();
    // Section drag along the velocity (eqs. 6, 10, 19, 25 corrected) or its chordwise part.
    let (mut drag_n, mut drag_t, mut drag_s) = if fin.chordwise_drag {
        let k = -fin.drag * pow_three_fifths(u);
        (k * un, k * ut, 0.0)
    } else {
        let k = -fin.drag * pow_three_fifths(speed);
        (k * un, k * ut, k * us)
    };
    let (mut lift_n, mut lift_t) = (0.0, 0.0);
    if u2 > 0.0 {
        let wagner = if fin.wagner_per_m > 0.0 {
            wagner_factor(fin.wagner_per_m * u * fin.stroke_time_s)
        } else {
            1.0
        };
        let slope = fin.slope * wagner;
        let unc = un - fin.circulation_offset;
        lift_n = -h * (slope * ut.abs() * unc + fin.normal_force * un.abs() * un);
        if ut > 0.0 {
            lift_t = h * fin.suction * slope * un * un * (ut * ut / u2);
        }
        if fin.induced > 0.0 {
            let cl = slope * (un.abs() * ut.abs() / u2);
            let k = -h * u * cl * cl * fin.induced;
            drag_n += k * un;
            drag_t += k * ut;
        }
    }
    if fin.friction > 0.0 {
        drag_s -= h * fin.friction * us.abs() * us;
    }
    let pressure_n = match fin.pressure {
        1 => -h * speed * un,
        2 if un != 0.0 => -h * speed2 * un.signum(),
        _ => 0.0,
    };
    [lift_n, lift_t, drag_n, drag_t, drag_s, pressure_n]
}
