//! Viscous relief of the Munk moment. Potential flow gives a slender body the
//! destabilising yaw moment `(m_22 - m_11) u v` (in the dynamics, the `p x v` term of the
//! Kirchhoff equations); on real hulls flow separation over the afterbody carries away part
//! of it, so manoeuvring models scale it by an empirical factor (e.g. Fossen, "Handbook of
//! Marine Craft Hydrodynamics and Motion Control", 2011, sec. 6.4, on the Munk moment and
//! its viscous correction). This component returns `-f (M_A v) x v` (translational added
//! mass only), cancelling the fraction f of the Munk moment; f = 0 is pure potential flow.

use tursiops_robot::Vec3;

use crate::force_model::{ForceInput, ForceModel, Wrench};

/// Cancels a fraction of the potential-flow Munk moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MunkRelief {
    /// Fraction f of the Munk moment cancelled, in [0, 1].
    pub fraction: f64,
}

impl ForceModel for MunkRelief {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let a = input.robot.added_mass().diagonal;
        let v = input.body.linear_velocity_m_s;
        let p = Vec3::new(a[0] * v.x, a[1] * v.y, a[2] * v.z);
        Wrench {
            force: Vec3::zeros(),
            torque: -self.fraction * p.cross(&v),
        }
    }

    fn name(&self) -> &str {
        "munk_relief"
    }
}
