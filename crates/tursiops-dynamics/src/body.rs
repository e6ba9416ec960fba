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
    /// Fossen's truncation of the added mass's Coriolis terms: the added mass about its
    /// own centre and that centre (see [`BodyDynamics::zero_munk_terms`]).
    munk_zeroed: Option<(Matrix6<f64>, Vec3)>,
}

const PLANAR: [usize; 3] = [0, 1, 5];

impl BodyDynamics {
    /// Rigid-body mass and inertia from the robot's composite rest pose, added mass from
    /// its hydro annotations (diagonal, eq. 45, about the point the hydro file names,
    /// moved to the origin by `M_O = H(c)^T M_c H(c)`, Fossen 2021 eq. 3.34), with the
    /// Munk terms zeroed where the hydro file asks for it.
    pub fn from_robot(
        robot: &Robot,
        options: DynamicsOptions,
    ) -> Result<BodyDynamics, DynamicsError> {
        let a = robot.added_mass();
        let m = robot.rigid_body().mass_matrix();
        let added = a.matrix_about_origin();
        let mut dynamics = BodyDynamics::new(m, added, options)?;
        if a.zero_munk_terms {
            dynamics.munk_zeroed = Some((a.matrix(), a.centre_m));
        }
        Ok(dynamics)
    }

    /// Whether the added mass's Munk terms in pitch and yaw are dropped.
    ///
    /// Fossen's REMUS 100 model (Fossen 2021, sec. 8.4.2; `remus100.py`) sets the entries
    /// of the added-mass Coriolis matrix `C_A(nu)` (eq. 6.43, about the hull's centre)
    /// that couple the linear velocity with pitch and yaw to zero: `C_A[0][4]`,
    /// `C_A[0][5]`, `C_A[1][5]`, `C_A[2][4]` and their transposes `C_A[4][0]`,
    /// `C_A[4][2]`, `C_A[5][0]`, `C_A[5][1]`. With `a = M_A11 v_c + M_A12 omega`, the added
    /// linear momentum at the centre, that removes `(a_z q - a_y r, a_x r, -a_x q)` from
    /// the force and `(0, a_x w - a_z u, a_y u - a_x v)` from the moment, which holds the
    /// destabilising Munk moment `(M_A22 - M_A11) u v` in yaw and `(M_A11 - M_A33) u w`
    /// in pitch. `false` for the full Kirchhoff equations.
    #[must_use]
    pub fn zero_munk_terms(&self) -> bool {
        self.munk_zeroed.is_some()
    }

    /// What Fossen's truncation adds back to the right-hand side: the zeroed entries of
    /// `C_A(nu) nu` at the added mass's centre, moved to the origin.
    #[inline]
    fn munk_correction(&self, v: &Vec3, w: &Vec3) -> Option<Wrench> {
        let (ma, c) = self.munk_zeroed.as_ref()?;
        let vc = v + w.cross(c);
        let nu = Vector6::new(vc.x, vc.y, vc.z, w.x, w.y, w.z);
        let a = (ma * nu).fixed_rows::<3>(0).into_owned();
        let force = Vec3::new(a.z * w.y - a.y * w.z, a.x * w.z, -a.x * w.y);
        let moment = Vec3::new(0.0, a.x * vc.z - a.z * vc.x, a.y * vc.x - a.x * vc.y);
        Some(Wrench {
            force,
            torque: moment + c.cross(&force),
        })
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
            munk_zeroed: None,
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
        if let Some(extra) = self.munk_correction(v, w) {
            let wrench = *wrench + extra;
            return self.kirchhoff_accelerations(v, w, &wrench);
        }
        self.kirchhoff_accelerations(v, w, wrench)
    }

    #[inline]
    fn kirchhoff_accelerations(&self, v: &Vec3, w: &Vec3, wrench: &Wrench) -> (Vec3, Vec3) {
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
