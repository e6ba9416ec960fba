//! Gravity and buoyancy, the paper's eqs. 34-39 with the attitude as a quaternion (eq. 36
//! has typos; see docs/MODEL.md).

use tursiops_robot::Vec3;

use crate::force_model::{ForceInput, ForceModel, Wrench};

/// Weight at the centre of mass and buoyancy at the centre of buoyancy, both vertical in
/// the world frame and expressed in the body frame: `F_G = R^T (0, 0, -m g)`,
/// `F_B = R^T (0, 0, rho g V_B)`, `M_B = r_B x F_B` (eqs. 34-35, 38-39; the weight acts at
/// the origin, so it has no moment).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hydrostatics {
    /// Mass whose weight acts, kg (the robot's composite mass).
    pub mass_kg: f64,
}

impl ForceModel for Hydrostatics {
    #[inline]
    fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
        let robot = input.robot;
        let g = robot.fluid().gravity_m_s2;
        // The world's downward unit vector in the body frame, -R^T e_z: minus the third
        // row of the rotation matrix of the unit quaternion (w, x, y, z) (eq. 36 as
        // corrected), a third of the work of rotating a general vector.
        let q = input.body.attitude.quaternion();
        let (w, x, y, z) = (q.w, q.i, q.j, q.k);
        let down = Vec3::new(
            -2.0 * (x * z - w * y),
            -2.0 * (y * z + w * x),
            2.0 * (x * x + y * y) - 1.0,
        );
        let weight = self.mass_kg * g * down;
        let buoyancy = -robot.fluid().density_kg_m3 * g * robot.body().buoyancy_volume_m3 * down;
        Wrench {
            force: weight + buoyancy,
            torque: robot.body().centre_of_buoyancy_m.cross(&buoyancy),
        }
    }

    fn name(&self) -> &str {
        "hydrostatics"
    }
}
