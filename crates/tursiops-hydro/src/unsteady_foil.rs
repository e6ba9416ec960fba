//! Unsteady thin-aerofoil theory for a fin: Theodorsen's lift and moment with their
//! circulatory and non-circulatory parts (T. Theodorsen, "General theory of aerodynamic
//! instability and the mechanism of flutter", NACA Report 496, 1935), and Garrick's
//! leading-edge suction and thrust (I. E. Garrick, "Propulsion of a flapping and
//! oscillating airfoil", NACA Report 567, 1936), the theory applied to cetacean flukes by
//! Chopra and Kambe (J. Fluid Mech. 79, 1977).
//!
//! Each fin is a two-dimensional flat plate of chord c = 2b and span `S / c`, moving
//! through still fluid with its centroid at mid-chord. In the fin's own axes (chord e
//! towards the geometric leading edge, normal n, nose-up axis `e x n`) and with the fin's
//! velocity V and total angular velocity Omega through the fluid:
//!
//! ```text
//! U     = V . e                     chordwise speed (the free stream of the theory)
//! w     = V . n                     normal velocity at mid-chord
//! q     = Omega . (e x n)           pitch rate (nose up)
//! w34   = w - q b / 2               normal velocity at the three-quarter chord
//! Q_c   = C(k) w34                  its circulatory response, k = omega b / |U|
//! N_c   = -2 pi rho U b s Q_c       circulatory normal force, at the quarter chord
//! N_nc  = -pi rho b^2 s dw/dt       apparent-mass normal force, at mid-chord
//! M_nc  = -pi rho b^2 s (U q b / 2 + b^2 dq/dt / 8)   apparent-mass couple, nose up
//! M_p   = -pi rho b^2 s (s^2 / 12) dp/dt              apparent-mass couple about the chord
//! S     = 2 pi rho b s eta (Q_c + q b / 2)^2          leading-edge suction, along e
//! ```
//!
//! `p = Omega . e` is the roll rate about the chord, which makes `w` vary along the span
//! (a flapping pectoral fin); `M_p` is the strips' apparent-mass forces summed over the
//! span. The rest are Theodorsen's expressions (his `h` positive down, `alpha` nose up) written with
//! the fin's own velocities, so that a fin pitching about any axis, heaving, or both, is
//! covered without naming the axis; `Q_c` and `Q_c + q b / 2` are Garrick's circulatory
//! and leading-edge terms. Theodorsen's function `C(k) = F + i G` is exact for motion at
//! one frequency: at the fin's beat frequency omega (the gait's, from the kinematics) the
//! time-domain response of a signal at that frequency is `F w34 + (G / omega) dw34/dt`.
//! A fin without a beat frequency (a commanded joint) sees the quasi-steady `C = 1`.
//!
//! What the fin's acceleration holds: the kinematics' acceleration relative to the body
//! and the rotating-frame terms of the body's velocity; the body's own acceleration is
//! left out (its part is the fin's added mass, which belongs to the mass matrix;
//! docs/MODEL.md). The fluid is inviscid: no skin friction on the fin.

use tursiops_robot::{Robot, Side, Surface, SurfaceRole};

use crate::force_model::{FinMotion, ForceInput, ForceModel, Wrench};
use crate::validity::{FlowConditions, shown};

/// Which wake the circulatory force sees.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Wake {
    /// Theodorsen's function at the fin's beat frequency (default).
    #[default]
    Theodorsen,
    /// No wake lag: `C = 1`, the quasi-steady thin aerofoil with apparent mass.
    QuasiSteady,
}

/// Unsteady thin-aerofoil theory on the caudal fin, the pectoral fins, or both.
#[derive(Clone, Debug, PartialEq)]
pub struct UnsteadyFoil {
    /// Applied to the caudal fin.
    pub caudal: bool,
    /// Applied to the pectoral fins.
    pub pectoral: bool,
    /// Leading-edge suction efficiency eta, 0-1: the share of Garrick's suction that a
    /// real leading edge keeps (1: the theory's full suction, a rounded leading edge in
    /// attached flow; 0: a sharp edge that separates).
    pub leading_edge_suction: f64,
    /// The wake model.
    pub wake: Wake,
}

impl Default for UnsteadyFoil {
    fn default() -> Self {
        UnsteadyFoil {
            caudal: true,
            pectoral: false,
            leading_edge_suction: 1.0,
            wake: Wake::Theodorsen,
        }
    }
}

/// Theodorsen's function `C(k) = F(k) + i G(k) = H1(k) / (H1(k) + i H0(k))`, with
/// `H_n = J_n - i Y_n` the Hankel functions of the second kind. `C(0) = 1`, `C(inf) = 1/2`.
#[must_use]
pub fn theodorsen(k: f64) -> (f64, f64) {
    if k.is_nan() || k <= 0.0 {
        return (1.0, 0.0);
    }
    if !k.is_finite() {
        return (0.5, 0.0);
    }
    let (j0, j1, y0, y1) = bessel(k);
    let a = j1 + y0;
    let b = j0 - y1;
    let d = a * a + b * b;
    ((j1 * a - y1 * b) / d, -(j1 * b + y1 * a) / d)
}

/// `J0, J1, Y0, Y1` at `x > 0`: the polynomial approximations of Abramowitz and Stegun,
/// "Handbook of Mathematical Functions" (1964), 9.4.1-9.4.6 (errors below 1e-7).
fn bessel(x: f64) -> (f64, f64, f64, f64) {
    use std::f64::consts::FRAC_2_PI;
    if x <= 3.0 {
        let t = (x / 3.0) * (x / 3.0);
        let poly = |c: &[f64]| c.iter().rev().fold(0.0, |acc, &v| acc * t + v);
        let j0 = poly(&[
            1.0, -2.2499997, 1.2656208, -0.3163866, 0.0444479, -0.0039444, 0.0002100,
        ]);
        let j1 = x * poly(&[
            0.5,
            -0.56249985,
            0.21093573,
            -0.03954289,
            0.00443319,
            -0.00031761,
            0.00001109,
        ]);
        let ln = (x / 2.0).ln();
        let y0 = FRAC_2_PI * ln * j0
            + poly(&[
                0.36746691,
                0.60559366,
                -0.74350384,
                0.25300117,
                -0.04261214,
                0.00427916,
                -0.00024846,
            ]);
        let y1 = (FRAC_2_PI * x * ln * j1
            + poly(&[
                -FRAC_2_PI, 0.2212091, 2.1682709, -1.3164827, 0.3123951, -0.0400976, 0.0027873,
            ]))
            / x;
        (j0, j1, y0, y1)
    } else {
        let u = 3.0 / x;
        let poly = |c: &[f64]| c.iter().rev().fold(0.0, |acc, &v| acc * u + v);
        let f0 = poly(&[
            0.79788456,
            -0.00000077,
            -0.00552740,
            -0.00009512,
            0.00137237,
            -0.00072805,
            0.00014476,
        ]);
        let t0 = x + poly(&[
            -std::f64::consts::FRAC_PI_4,
            -0.04166397,
            -0.00003954,
            0.00262573,
            -0.00054125,
            -0.00029333,
            0.00013558,
        ]);
        let f1 = poly(&[
            0.79788456,
            0.00000156,
            0.01659667,
            0.00017105,
            -0.00249511,
            0.00113653,
            -0.00020033,
        ]);
        let t1 = x + poly(&[
            -2.35619449,
            0.12499612,
            0.00005650,
            -0.00637879,
            0.00074348,
            0.00079824,
            -0.00029166,
        ]);
        let r = 1.0 / x.sqrt();
        (
            r * f0 * t0.cos(),
            r * f1 * t1.cos(),
            r * f0 * t0.sin(),
            r * f1 * t1.sin(),
        )
    }
}

/// The circulatory response `F w + (G / omega) dw/dt` to a fin's normal velocity `w`
/// changing at `w_dot`, for motion at the beat's angular frequency `beat` (positive), of a
/// fin of half chord `b` at chordwise speed `u`: Theodorsen's `C(k) = F + i G`,
/// `k = omega b / |u|` (`C = 1/2` at `u = 0`), exact for motion at one frequency. Out of
/// line: the Bessel functions would otherwise grow every caller's inlined code.
#[inline(never)]
pub(crate) fn wake_response(w: f64, w_dot: f64, beat: f64, b: f64, u: f64) -> f64 {
    let reduced = if u != 0.0 {
        beat * b / u.abs()
    } else {
        f64::INFINITY
    };
    let (f, g) = theodorsen(reduced);
    f * w + g / beat * w_dot
}

/// Component names of one fin: circulatory force, apparent mass, suction.
fn labels(s: &Surface) -> [&'static str; 3] {
    match (s.role, s.side) {
        (SurfaceRole::Caudal, _) => ["caudal_circulatory", "caudal_added_mass", "caudal_suction"],
        (SurfaceRole::Pectoral, Some(Side::Left)) => [
            "pectoral_left_circulatory",
            "pectoral_left_added_mass",
            "pectoral_left_suction",
        ],
        (SurfaceRole::Pectoral, Some(Side::Right)) => [
            "pectoral_right_circulatory",
            "pectoral_right_added_mass",
            "pectoral_right_suction",
        ],
        (SurfaceRole::Pectoral, None) => [
            "pectoral_circulatory",
            "pectoral_added_mass",
            "pectoral_suction",
        ],
        (SurfaceRole::Dorsal, _) => ["dorsal_circulatory", "dorsal_added_mass", "dorsal_suction"],
    }
}

impl UnsteadyFoil {
    fn applies(&self, s: &Surface) -> bool {
        match s.role {
            SurfaceRole::Caudal => self.caudal,
            SurfaceRole::Pectoral => self.pectoral,
            SurfaceRole::Dorsal => false,
        }
    }
}

impl ForceModel for UnsteadyFoil {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut total = Wrench::zero();
        self.for_each_component(input, &mut |_, w| total += w);
        total
    }

    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        let robot = input.robot;
        let rho = robot.fluid().density_kg_m3;
        let body = input.body;
        let pi = std::f64::consts::PI;
        for (s, k) in robot.surfaces().iter().zip(&input.kinematics.surfaces) {
            if !self.applies(s) || s.chord_m <= 0.0 {
                continue;
            }
            let b = 0.5 * s.chord_m;
            let span = s.area_m2 / s.chord_m;
            let (e, n) = (k.chord, k.normal);
            let r = k.position_m;
            let motion = FinMotion::of(body, k);
            let FinMotion {
                velocity: v,
                w,
                w_dot,
                q,
                q_dot,
                ..
            } = motion;
            let u = v.dot(&e);
            let w34 = w - 0.5 * b * q;
            let w34_dot = w_dot - 0.5 * b * q_dot;
            let beat = std::f64::consts::TAU * k.beat_frequency_hz;
            let q_c = match self.wake {
                Wake::Theodorsen if beat > 0.0 => wake_response(w34, w34_dot, beat, b, u),
                _ => w34,
            };
            let circulatory = -2.0 * pi * rho * u * b * span * q_c;
            sink(
                labels(s)[0],
                Wrench::at_point(circulatory * n, r + 0.5 * b * e),
            );
            sink(
                labels(s)[1],
                motion.apparent_mass(pi * rho * b * b * span, b, span, u, k),
            );
            let lead = q_c + 0.5 * b * q;
            let suction = 2.0 * pi * rho * b * span * self.leading_edge_suction * lead * lead;
            sink(labels(s)[2], Wrench::at_point(suction * e, r + b * e));
        }
    }

    fn name(&self) -> &str {
        "unsteady-foil"
    }

    fn uses_accelerations(&self) -> bool {
        true
    }

    /// Thin-aerofoil theory assumes attached flow (small incidence) and a two-dimensional
    /// foil: a fin of finite aspect ratio AR carries about `AR / (AR + 2)` of the strip's
    /// lift (Prandtl's lifting line with Helmbold's correction).
    fn validity(&self, robot: &Robot, flow: &FlowConditions, note: &mut dyn FnMut(String)) {
        let fins = [
            ("caudal", self.caudal, flow.caudal, SurfaceRole::Caudal),
            (
                "pectoral",
                self.pectoral,
                flow.pectoral,
                SurfaceRole::Pectoral,
            ),
        ];
        for (fin, on, f, role) in fins {
            if !on {
                continue;
            }
            if let Some(f) = &f {
                f.note_incidence("unsteady-foil", fin, note);
            }
            if let Some(s) = robot.surfaces().iter().find(|s| s.role == role) {
                let factor = s.aspect_ratio / (s.aspect_ratio + 2.0);
                if factor < 0.8 {
                    note(format!(
                        "unsteady-foil: the {fin} fin's aspect ratio {} is finite: two-dimensional theory gives it the strip's lift, about {} times what a lifting line gives (AR / (AR + 2) = {})",
                        shown(s.aspect_ratio),
                        shown(1.0 / factor),
                        shown(factor)
                    ));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Bessel functions against tabulated values (Abramowitz and Stegun, Table 9.1).
    #[test]
    fn bessel_functions_match_the_tables() {
        for (x, want) in [
            (1.0, [0.765_197_7, 0.440_050_6, 0.088_256_96, -0.781_212_8]),
            (2.0, [0.223_890_8, 0.576_724_8, 0.510_375_7, -0.107_032_4]),
            (5.0, [-0.177_596_8, -0.327_579_1, -0.308_517_6, 0.147_863_1]),
            (0.1, [0.997_501_6, 0.049_937_5, -1.534_238_7, -6.458_951_1]),
        ] {
            let (j0, j1, y0, y1) = bessel(x);
            for (got, want) in [j0, j1, y0, y1].iter().zip(want) {
                assert!(
                    (got - want).abs() < 2e-6 * want.abs().max(1.0),
                    "x {x}: {got} vs {want}"
                );
            }
        }
    }

    /// Theodorsen's function against his tabulated values (NACA Report 496, Table I) and
    /// its limits.
    #[test]
    fn theodorsen_function_matches_the_table() {
        for (k, f, g) in [
            (0.1, 0.8319, -0.1723),
            (0.5, 0.5979, -0.1507),
            (1.0, 0.5394, -0.1003),
        ] {
            let (ff, gg) = theodorsen(k);
            assert!(
                (ff - f).abs() < 5e-4 && (gg - g).abs() < 5e-4,
                "k {k}: {ff} {gg}"
            );
        }
        assert_eq!(theodorsen(0.0), (1.0, 0.0));
        let (f, g) = theodorsen(1e4);
        assert!((f - 0.5).abs() < 1e-4 && g.abs() < 1e-4, "{f} {g}");
        let (f, g) = theodorsen(1e-4);
        assert!((f - 1.0).abs() < 2e-3 && g.abs() < 2e-3, "{f} {g}");
    }
}
