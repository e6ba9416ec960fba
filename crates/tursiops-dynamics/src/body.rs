use nalgebra::{Matrix3, Matrix6, Vector6};
use tursiops_hydro::Wrench;
use tursiops_robot::{Robot, Vec3};

use crate::error::DynamicsError;

/// Options of the equations of motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DynamicsOptions {
    /// Keep the Munk moment `p x v` in the rotational equations (default `true`: the full
    /// Kirchhoff equations). `false` reproduces the paper's truncated eq. 48, with which a
    /// force-free body with anisotropic added mass does not conserve kinetic energy.
    pub munk_moment: bool,
    /// Restrict the motion to surge, sway and yaw in the horizontal plane (the paper's
    /// eq. 50); heave, roll and pitch are held at zero. Default `false` (6-DOF).
    pub planar: bool,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        DynamicsOptions {
            munk_moment: true,
            planar: false,
        }
    }
}

/// The body-frame equations of motion of a rigid body in an ideal fluid (Kirchhoff), with
/// the generalised mass matrix `M = M_RB + M_A` about the centre of mass.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyDynamics {
    mass: Matrix6<f64>,
    inverse: Matrix6<f64>,
    /// Inverse of the (u, v, r) block, for the planar mode.
    planar_inverse: Matrix3<f64>,
    options: DynamicsOptions,
}

const PLANAR: [usize; 3] = [0, 1, 5];

impl BodyDynamics {
    /// Rigid-body mass and inertia from the robot's composite rest pose, added mass from
    /// its hydro annotations (diagonal, eq. 45).
    pub fn from_robot(
        robot: &Robot,
        options: DynamicsOptions,
    ) -> Result<BodyDynamics, DynamicsError> {
        let rb = robot.rigid_body();
        let mut m = Matrix6::zeros();
        for i in 0..3 {
            m[(i, i)] = rb.mass_kg;
        }
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&rb.inertia_kg_m2);
        let mut added = Matrix6::zeros();
        for (i, a) in robot.added_mass().diagonal.iter().enumerate() {
            added[(i, i)] = *a;
        }
        BodyDynamics::new(m, added, options)
    }

    /// From a 6x6 rigid-body mass matrix and a 6x6 added-mass matrix (both about the
    /// centre of mass, body axes, ordered surge, sway, heave, roll, pitch, yaw).
    pub fn new(
        rigid: Matrix6<f64>,
        added: Matrix6<f64>,
        options: DynamicsOptions,
    ) -> Result<BodyDynamics, DynamicsError> {
        let mass = rigid + added;
        if !mass.iter().all(|v| v.is_finite()) {
            return Err(DynamicsError::MassMatrix {
                detail: "non-finite entry".into(),
            });
        }
        if (mass - mass.transpose()).abs().max() > 1e-9 * mass.abs().max().max(1.0) {
            return Err(DynamicsError::MassMatrix {
                detail: "not symmetric".into(),
            });
        }
        let chol = mass.cholesky().ok_or_else(|| DynamicsError::MassMatrix {
            detail: format!(
                "not positive definite (diagonal {:?})",
                mass.diagonal().as_slice()
            ),
        })?;
        let inverse = chol.inverse();
        let mut sub = Matrix3::zeros();
        for (a, &i) in PLANAR.iter().enumerate() {
            for (b, &j) in PLANAR.iter().enumerate() {
                sub[(a, b)] = mass[(i, j)];
            }
        }
        let planar_inverse = sub.try_inverse().ok_or_else(|| DynamicsError::MassMatrix {
            detail: "planar block is singular".into(),
        })?;
        Ok(BodyDynamics {
            mass,
            inverse,
            planar_inverse,
            options,
        })
    }

    /// The generalised mass matrix `M_RB + M_A`.
    #[must_use]
    pub fn mass_matrix(&self) -> &Matrix6<f64> {
        &self.mass
    }

    /// The options.
    #[must_use]
    pub fn options(&self) -> DynamicsOptions {
        self.options
    }

    /// Body-frame generalised momentum `(p, h) = M nu`.
    #[inline]
    #[must_use]
    pub fn momentum(&self, v: &Vec3, w: &Vec3) -> (Vec3, Vec3) {
        let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        let p = self.mass * nu;
        (
            p.fixed_rows::<3>(0).into_owned(),
            p.fixed_rows::<3>(3).into_owned(),
        )
    }

    /// Kinetic energy of body and entrained fluid, `nu^T M nu / 2`, J.
    #[inline]
    #[must_use]
    pub fn kinetic_energy(&self, v: &Vec3, w: &Vec3) -> f64 {
        let nu = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
        0.5 * nu.dot(&(self.mass * nu))
    }

    /// Body-frame accelerations `(dv/dt, domega/dt)` under the external wrench.
    #[inline]
    #[must_use]
    pub fn accelerations(&self, v: &Vec3, w: &Vec3, wrench: &Wrench) -> (Vec3, Vec3) {
        if self.options.planar {
            return self.planar_accelerations(v, w, wrench);
        }
        let (p, h) = self.momentum(v, w);
        let dp = p.cross(w) + wrench.force;
        let mut dh = h.cross(w) + wrench.torque;
        if self.options.munk_moment {
            dh += p.cross(v);
        }
        let rhs = Vector6::new(dp.x, dp.y, dp.z, dh.x, dh.y, dh.z);
        let a = self.inverse * rhs;
        (
            a.fixed_rows::<3>(0).into_owned(),
            a.fixed_rows::<3>(3).into_owned(),
        )
    }

    /// The planar equations (the paper's eq. 50): surge, sway and yaw with heave, roll and
    /// pitch rates zero, as the integrators hold them. The same Kirchhoff equations as the
    /// 6-DOF case with those terms dropped: `dp_x = p_y r + X`, `dp_y = -p_x r + Y`,
    /// `dh_z = (p_x v - p_y u) + N` (the Munk moment), solved with the (u, v, r) block.
    #[inline]
    fn planar_accelerations(&self, v: &Vec3, w: &Vec3, wrench: &Wrench) -> (Vec3, Vec3) {
        let m = &self.mass;
        let (u, sway, r) = (v.x, v.y, w.z);
        let px = m[(0, 0)] * u + m[(0, 1)] * sway + m[(0, 5)] * r;
        let py = m[(1, 0)] * u + m[(1, 1)] * sway + m[(1, 5)] * r;
        let mut dhz = wrench.torque.z;
        if self.options.munk_moment {
            dhz += px * sway - py * u;
        }
        let rhs = nalgebra::Vector3::new(py * r + wrench.force.x, -px * r + wrench.force.y, dhz);
        let a = self.planar_inverse * rhs;
        (Vec3::new(a[0], a[1], 0.0), Vec3::new(0.0, 0.0, a[2]))
    }
}
