//! Lighthill's elongated-body theory, large-amplitude form (M. J. Lighthill, "Large-
//! amplitude elongated-body theory of fish locomotion", Proc. R. Soc. B 179, 1971; in 3-D
//! F. Candelier, F. Boyer and A. Leroyer, J. Fluid Mech. 674, 2011), applied at the trailing
//! edge of every caudal fin.
//!
//! The fluid's momentum normal to the body, `m w n` per unit length with the virtual mass
//! `m` of the fin's cross-section, is shed into the wake at the trailing edge. Its
//! reaction on the body is
//!
//! ```text
//! F = [ 1/2 m w^2 t - m w u n ]_TE          (t: tangent pointing forward along the fin)
//! ```
//!
//! with `u = V.t`, `w = V.n` from the trailing edge's velocity V through the fluid. Signs
//! are fixed so that for small amplitudes the cycle mean is Lighthill's (1960) thrust
//! `T = 1/2 m [<h_t^2> - U^2 <h_x^2>]` (tested in `tests/lighthill.rs`). The
//! `-d/dt int m w n ds` term along the fin (its cycle mean vanishes for a periodic stroke;
//! it is the fin's added-mass reaction) is `added_mass_term`: for a rigid fin of chord c,
//! w is linear along the chord and the integral is `m c w_c n` at the centroid plus the
//! couple of its first moment, so the term is
//!
//! ```text
//! F = -m c d/dt (w_c n),   M_c = -m (c^3 / 12) d/dt (q (t x n))
//! ```
//!
//! with `w_c` the centroid's normal velocity and q the pitch rate about `t x n`. The time
//! derivatives hold the fin's acceleration relative to the body and the rotating-frame
//! terms; the body's own acceleration is left out (docs/MODEL.md).
//!
//! Slender-body theory's virtual mass `pi rho s^2 / 4` (s: the span) is the cross-flow
//! section's when the fin is slender (span small against chord). A fluke of aspect ratio
//! 3.7 is not: integrated over its chord, that virtual mass is s/c times the added mass of
//! the plate itself. [`VirtualMass::Plate`] takes the plate's three-dimensional added mass
//! instead and spreads it over the chord (docs/MODEL.md).

use tursiops_robot::{Surface, SurfaceRole, Vec3};

use crate::force_model::{FinMotion, ForceInput, ForceModel, Wrench};
use crate::validity::{FlowConditions, SLENDER_MAX_ASPECT_RATIO, shown};

/// Which virtual mass per unit length the trailing edge sheds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum VirtualMass {
    /// Slender-body theory (default): `m = pi rho s^2 / 4`, the virtual mass of a flat
    /// cross-section of span s (Lighthill 1960; exact only for a fin whose span is small
    /// against its chord).
    #[default]
    SlenderBody,
    /// The fin's own added mass as a rectangular plate, spread evenly over its chord:
    /// `m = C_A(b/a) rho pi a^2 b / 4 / c`, with a and b the plate's short and long sides
    /// (span and chord, whichever is shorter) and `C_A` the three-dimensional correction
    /// of a rectangular plate accelerating normal to itself ([`plate_added_mass_coefficient`]).
    /// For a slender fin (span much smaller than chord) this tends to slender-body theory;
    /// for a high-aspect-ratio fin to the strip (two-dimensional) added mass
    /// `rho pi c s / 4` times `C_A`.
    Plate,
}

/// The reactive trailing-edge force of Lighthill's large-amplitude theory.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighthill {
    /// Multiplier of the virtual mass (1 = the theory).
    pub virtual_mass_scale: f64,
    /// Which virtual mass.
    pub virtual_mass: VirtualMass,
    /// Whether the `-d/dt int m w n ds` term along the fin is included.
    pub added_mass_term: bool,
}

impl Default for Lighthill {
    fn default() -> Self {
        Lighthill {
            virtual_mass_scale: 1.0,
            virtual_mass: VirtualMass::SlenderBody,
            added_mass_term: false,
        }
    }
}

/// Added-mass coefficient `C_A` of a thin rectangular plate of sides a <= b accelerating
/// normal to itself, against `b / a`: the added mass is `C_A rho pi a^2 b / 4`, and
/// `C_A` tends to 1 (the strip's two-dimensional value) as `b / a` grows. Linear between
/// the tabulated ratios of DNV-RP-C205 (2010), Table A-2 (after Meyerhoff 1970); 1 beyond
/// the last. Ratios below 1 are read as their inverse.
#[must_use]
pub fn plate_added_mass_coefficient(ratio: f64) -> f64 {
    const TABLE: [(f64, f64); 14] = [
        (1.0, 0.579),
        (1.25, 0.642),
        (1.5, 0.690),
        (1.59, 0.704),
        (2.0, 0.757),
        (2.5, 0.801),
        (3.0, 0.830),
        (3.17, 0.840),
        (4.0, 0.872),
        (5.0, 0.897),
        (6.25, 0.917),
        (8.0, 0.934),
        (10.0, 0.947),
        (1000.0, 1.0),
    ];
    if !ratio.is_finite() || ratio <= 0.0 {
        return 1.0;
    }
    let r = if ratio < 1.0 { 1.0 / ratio } else { ratio };
    for w in TABLE.windows(2) {
        let ((r0, c0), (r1, c1)) = (w[0], w[1]);
        if r <= r1 {
            return c0 + (c1 - c0) * (r - r0) / (r1 - r0);
        }
    }
    1.0
}

/// The added mass of a rectangular flat plate of `chord` and `span` accelerating normal to
/// itself in fluid of density `rho`, kg: `C_A rho pi a^2 b / 4` with `a` the shorter side,
/// `b` the longer and `C_A(b / a)` from DNV-RP-C205 Table A-2
/// ([`plate_added_mass_coefficient`]; 0.579 for a square, 1 for a long strip, whose
/// added mass is the two-dimensional section's `rho pi (c/2)^2` per unit span). Zero for a
/// degenerate plate.
///
/// ```
/// use tursiops_hydro::lighthill::plate_added_mass_kg;
/// // A pectoral fin of 0.1 m chord and 0.2 m span in water: C_A(2) = 0.757.
/// let m = plate_added_mass_kg(0.1, 0.2, 1000.0);
/// assert!((m - 0.757 * 1000.0 * std::f64::consts::PI * 0.01 * 0.2 / 4.0).abs() < 1e-12);
/// assert_eq!(plate_added_mass_kg(0.1, 0.2, 1000.0), plate_added_mass_kg(0.2, 0.1, 1000.0));
/// ```
#[must_use]
pub fn plate_added_mass_kg(chord: f64, span: f64, rho: f64) -> f64 {
    let (a, b) = if span <= chord {
        (span, chord)
    } else {
        (chord, span)
    };
    if !(a > 0.0 && b.is_finite()) {
        return 0.0;
    }
    plate_added_mass_coefficient(b / a) * rho * std::f64::consts::PI * a * a * b / 4.0
}

impl Lighthill {
    /// The virtual mass per unit length that `surface` sheds in fluid of density `rho`,
    /// kg/m, scale included.
    #[must_use]
    pub fn virtual_mass_per_length(&self, surface: &Surface, rho: f64) -> f64 {
        let span = (surface.aspect_ratio * surface.area_m2).sqrt();
        let pi = std::f64::consts::PI;
        let m = match self.virtual_mass {
            VirtualMass::SlenderBody => pi * rho * span * span / 4.0,
            VirtualMass::Plate => {
                let chord = surface.chord_m;
                if chord > 0.0 {
                    plate_added_mass_kg(chord, span, rho) / chord
                } else {
                    0.0
                }
            }
        };
        self.virtual_mass_scale * m
    }
}

/// The reaction on the body of the momentum shed at a trailing edge: virtual mass per
/// unit length `m` (kg/m), trailing-edge velocity through the fluid `v`, forward unit
/// tangent `t` and unit normal `n`. Returns `1/2 m w^2 t - m w u n`.
#[inline]
#[must_use]
pub fn trailing_edge_force(m: f64, v: &Vec3, t: &Vec3, n: &Vec3) -> Vec3 {
    let u = v.dot(t);
    let w = v.dot(n);
    0.5 * m * w * w * t - m * w * u * n
}

/// `-d/dt int m w n ds` over a rigid fin of chord `chord` whose centroid kinematics are
/// `k`: the force at the centroid and the couple of the normal velocity's linear part.
fn added_mass_reaction(
    input: &ForceInput<'_>,
    k: &tursiops_robot::ElementKinematics,
    m: f64,
    chord: f64,
) -> Wrench {
    let f = FinMotion::of(input.body, k);
    let n = k.normal;
    let n_dot = f.omega.cross(&n);
    let force = -m * chord * (f.w_dot * n + f.w * n_dot);
    let couple =
        -m * chord.powi(3) / 12.0 * (f.q_dot * f.pitch_axis + f.q * f.omega.cross(&f.pitch_axis));
    let mut out = Wrench::at_point(force, k.position_m);
    out.torque += couple;
    out
}

impl ForceModel for Lighthill {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let mut total = Wrench::zero();
        self.for_each_component(input, &mut |_, w| total += w);
        total
    }

    fn for_each_component(&self, input: &ForceInput<'_>, sink: &mut dyn FnMut(&str, Wrench)) {
        let robot = input.robot;
        let rho = robot.fluid().density_kg_m3;
        for (surface, k) in robot.surfaces().iter().zip(&input.kinematics.surfaces) {
            if surface.role != SurfaceRole::Caudal {
                continue;
            }
            // The chord towards the leading edge (the surface's `leading_edge_axis`).
            let t = k.chord;
            let te = k.position_m - 0.5 * surface.chord_m * t;
            // The trailing edge moves with the fin: v_c + omega_fin x (te - centroid).
            let v_rel = k.velocity_m_s + k.angular_velocity_rad_s.cross(&(te - k.position_m));
            let v = input.body.point_velocity(&te, &v_rel);
            let m = self.virtual_mass_per_length(surface, rho);
            let f = trailing_edge_force(m, &v, &t, &k.normal);
            sink("caudal_reactive", Wrench::at_point(f, te));
            if self.added_mass_term {
                sink(
                    "caudal_added_mass",
                    added_mass_reaction(input, k, m, surface.chord_m),
                );
            }
        }
    }

    fn uses_accelerations(&self) -> bool {
        self.added_mass_term
    }

    fn name(&self) -> &str {
        "lighthill"
    }

    fn validity(
        &self,
        robot: &tursiops_robot::Robot,
        _flow: &FlowConditions,
        note: &mut dyn FnMut(String),
    ) {
        let rho = robot.fluid().density_kg_m3;
        for s in robot.surfaces() {
            if s.role != SurfaceRole::Caudal || s.aspect_ratio <= SLENDER_MAX_ASPECT_RATIO {
                continue;
            }
            let span = (s.aspect_ratio * s.area_m2).sqrt();
            let m = self.virtual_mass_per_length(s, rho);
            let what = match self.virtual_mass {
                VirtualMass::SlenderBody => {
                    let plate = Lighthill {
                        virtual_mass: VirtualMass::Plate,
                        ..Lighthill::default()
                    }
                    .virtual_mass_per_length(s, rho);
                    format!(
                        "its slender-body virtual mass {} kg/m is {} times the plate's own added mass spread over the chord ({} kg/m)",
                        shown(m),
                        shown(m / plate),
                        shown(plate)
                    )
                }
                VirtualMass::Plate => format!(
                    "the plate's added mass ({} kg/m, C_A {}) corrects the virtual mass, not the three-dimensional wake",
                    shown(m),
                    shown(plate_added_mass_coefficient(span / s.chord_m))
                ),
            };
            note(format!(
                "lighthill: the caudal fin is not slender: aspect ratio {} (span {} m, chord {} m) is above {SLENDER_MAX_ASPECT_RATIO}; {what}",
                shown(s.aspect_ratio),
                shown(span),
                shown(s.chord_m)
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table's own points, interpolation between them, the limit 1, and a ratio below
    /// 1 read as its inverse.
    #[test]
    fn plate_coefficient_follows_dnv_table_a2() {
        assert_eq!(plate_added_mass_coefficient(1.0), 0.579);
        assert_eq!(plate_added_mass_coefficient(2.0), 0.757);
        assert!((plate_added_mass_coefficient(3.5) - 0.8527).abs() < 1e-4);
        assert_eq!(
            plate_added_mass_coefficient(0.5),
            plate_added_mass_coefficient(2.0)
        );
        assert_eq!(plate_added_mass_coefficient(1e6), 1.0);
        let mut last = 0.0;
        for i in 0..2000 {
            let c = plate_added_mass_coefficient(1.0 + f64::from(i) * 0.01);
            assert!(c >= last && c <= 1.0);
            last = c;
        }
    }

    /// The fin's added-mass reaction by hand: a fluke heaving `h0 sin(omega t)` normal to
    /// itself feels `-m c hddot n`, no couple, and nothing on average over a stroke.
    #[test]
    fn added_mass_term_of_a_heaving_fin_is_minus_m_c_hddot() {
        use crate::{BodyState, ForceInput};
        use tursiops_robot::{ElementKinematics, Kinematics};
        let robot = tursiops_robot::Robot::dolphin().expect("embedded dolphin");
        let model = Lighthill {
            virtual_mass: VirtualMass::Plate,
            added_mass_term: true,
            ..Lighthill::default()
        };
        let fluke = &robot.surfaces()[0];
        let m = model.virtual_mass_per_length(fluke, robot.fluid().density_kg_m3);
        let mut kin = Kinematics::new(&robot);
        let body = BodyState {
            linear_velocity_m_s: Vec3::new(0.4, 0.0, 0.0),
            ..BodyState::default()
        };
        let (h0, w) = (0.01, std::f64::consts::TAU);
        let mut mean = 0.0;
        let n = 1000;
        for i in 0..n {
            let t = f64::from(i) / f64::from(n);
            kin.surfaces[0] = ElementKinematics {
                position_m: Vec3::new(-0.5, 0.0, h0 * (w * t).sin()),
                velocity_m_s: Vec3::new(0.0, 0.0, h0 * w * (w * t).cos()),
                acceleration_m_s2: Vec3::new(0.0, 0.0, -h0 * w * w * (w * t).sin()),
                ..ElementKinematics::default()
            };
            let mut got = None;
            model.for_each_component(&ForceInput::new(&robot, &kin, &body, t), &mut |c, wr| {
                if c == "caudal_added_mass" {
                    got = Some(wr);
                }
            });
            let got = got.expect("the term");
            let want = m * fluke.chord_m * h0 * w * w * (w * t).sin();
            assert!(
                (got.force.z - want).abs() < 1e-9 * (1.0 + want.abs()),
                "{got:?} vs {want}"
            );
            assert!(got.force.x.abs() < 1e-12 && got.force.y.abs() < 1e-12);
            let r = kin.surfaces[0].position_m;
            assert!((got.torque - r.cross(&got.force)).norm() < 1e-12);
            mean += got.force.z / f64::from(n);
        }
        assert!(mean.abs() < 1e-9, "{mean}");
    }

    fn surface(chord: f64, span: f64) -> Surface {
        let robot = tursiops_robot::Robot::dolphin().expect("embedded dolphin");
        let mut s = robot.surfaces()[0].clone();
        s.chord_m = chord;
        s.area_m2 = chord * span;
        s.aspect_ratio = span / chord;
        s
    }

    /// The plate's virtual mass is continuous through the square plate, tends to
    /// slender-body theory for a slender fin, and to the strip value `rho pi c s / 4` for a
    /// long span.
    #[test]
    fn plate_virtual_mass_has_the_slender_and_strip_limits() {
        let plate = Lighthill {
            virtual_mass: VirtualMass::Plate,
            ..Lighthill::default()
        };
        let slender = Lighthill::default();
        let rho = 1000.0;
        let pi = std::f64::consts::PI;
        let below = plate.virtual_mass_per_length(&surface(0.2, 0.2 * (1.0 - 1e-9)), rho);
        let above = plate.virtual_mass_per_length(&surface(0.2, 0.2 * (1.0 + 1e-9)), rho);
        assert!((below - above).abs() < 1e-6 * above, "{below} {above}");
        let thin = surface(1.0, 1e-3);
        let ratio =
            plate.virtual_mass_per_length(&thin, rho) / slender.virtual_mass_per_length(&thin, rho);
        assert!((ratio - 1.0).abs() < 1e-9, "{ratio}");
        let long = surface(0.1, 200.0);
        let strip = rho * pi * 0.1 * 200.0 / 4.0;
        assert!((plate.virtual_mass_per_length(&long, rho) / strip - 1.0).abs() < 1e-3);
        // The dolphin's fluke: 56 kg/m against slender-body theory's 241.
        let robot = tursiops_robot::Robot::dolphin().expect("embedded dolphin");
        let fluke = &robot.surfaces()[0];
        let m = plate.virtual_mass_per_length(fluke, 1000.0);
        let s = slender.virtual_mass_per_length(fluke, 1000.0);
        assert!((m - 56.2).abs() < 0.5 && (s - 241.0).abs() < 1.0, "{m} {s}");
    }
}
