//! Lighthill's elongated-body theory, large-amplitude form (M. J. Lighthill, "Large-
//! amplitude elongated-body theory of fish locomotion", Proc. R. Soc. B 179, 1971; in 3-D
//! F. Candelier, F. Boyer and A. Leroyer, J. Fluid Mech. 674, 2011), applied at the trailing
//! edge of every caudal fin.
//!
//! The fluid's momentum normal to the body, `m w n` per unit length with the virtual mass
//! `m = pi rho s^2 / 4` (s: the local span), is shed into the wake at the trailing edge. Its
//! reaction on the body is
//!
//! ```text
//! F = [ 1/2 m w^2 t - m w u n ]_TE          (t: tangent pointing forward along the fin)
//! ```
//!
//! with `u = V.t`, `w = V.n` from the trailing edge's velocity V through the fluid. Signs
//! are fixed so that for small amplitudes the cycle mean is Lighthill's (1960) thrust
//! `T = 1/2 m [<h_t^2> - U^2 <h_x^2>]` (tested in `tests/lighthill.rs`). The
//! `-d/dt int m w n ds` term along the fin, whose cycle mean vanishes for a periodic
//! stroke and which needs the fin's acceleration (an added-mass term of the fin), is not
//! included (docs/MODEL.md).

use tursiops_robot::{SurfaceRole, Vec3};

use crate::model::{ForceInput, ForceModel, Wrench};

/// The reactive trailing-edge force of Lighthill's large-amplitude theory.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighthill {
    /// Multiplier of the virtual mass `pi rho s^2 / 4` (1 = slender-body theory).
    pub virtual_mass_scale: f64,
}

impl Default for Lighthill {
    fn default() -> Self {
        Lighthill {
            virtual_mass_scale: 1.0,
        }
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
            let span = (surface.aspect_ratio * surface.area_m2).sqrt();
            let m = self.virtual_mass_scale * std::f64::consts::PI * rho * span * span / 4.0;
            let f = trailing_edge_force(m, &v, &t, &k.normal);
            sink("caudal_reactive", Wrench::at_point(f, te));
        }
    }

    fn name(&self) -> &str {
        "lighthill"
    }
}
