use nalgebra::{Quaternion, SVector, UnitQuaternion};
use tursiops_robot::Vec3;

/// Dimension of the state vector.
pub const STATE_DIM: usize = 13;

/// The flat state vector the integrators advance:
/// `[x, y, z | q_w, q_x, q_y, q_z | u, v, w | p, q, r]` (world position, body-to-world
/// attitude quaternion, body-frame linear and angular velocity).
pub type StateVector = SVector<f64, STATE_DIM>;

/// Rigid-body state: world position, unit-quaternion attitude, body-frame velocities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State(pub StateVector);

impl State {
    /// A state from its parts.
    #[must_use]
    pub fn new(
        position_m: Vec3,
        attitude: UnitQuaternion<f64>,
        linear_m_s: Vec3,
        angular_rad_s: Vec3,
    ) -> State {
        let q = attitude.quaternion();
        let mut y = StateVector::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&position_m);
        y[3] = q.w;
        y[4] = q.i;
        y[5] = q.j;
        y[6] = q.k;
        y.fixed_rows_mut::<3>(7).copy_from(&linear_m_s);
        y.fixed_rows_mut::<3>(10).copy_from(&angular_rad_s);
        State(y)
    }

    /// At rest at the origin, level, heading along world x.
    #[must_use]
    pub fn rest() -> State {
        State::new(
            Vec3::zeros(),
            UnitQuaternion::identity(),
            Vec3::zeros(),
            Vec3::zeros(),
        )
    }

    /// World position of the centre of mass, m.
    #[inline]
    #[must_use]
    pub fn position(&self) -> Vec3 {
        self.0.fixed_rows::<3>(0).into_owned()
    }

    /// Attitude (normalised).
    #[inline]
    #[must_use]
    pub fn attitude(&self) -> UnitQuaternion<f64> {
        let q = Quaternion::new(self.0[3], self.0[4], self.0[5], self.0[6]);
        // One reciprocal and four products rather than four divisions (this runs in every
        // stage of every step).
        let n = q.norm();
        if n > 0.0 {
            UnitQuaternion::new_unchecked(q * (1.0 / n))
        } else {
            UnitQuaternion::from_quaternion(q)
        }
    }

    /// Body-frame linear velocity, m/s.
    #[inline]
    #[must_use]
    pub fn linear_velocity(&self) -> Vec3 {
        self.0.fixed_rows::<3>(7).into_owned()
    }

    /// Body-frame angular velocity, rad/s.
    #[inline]
    #[must_use]
    pub fn angular_velocity(&self) -> Vec3 {
        self.0.fixed_rows::<3>(10).into_owned()
    }

    /// Heading (yaw) angle, rad, in (-pi, pi].
    #[must_use]
    pub fn yaw(&self) -> f64 {
        self.attitude().euler_angles().2
    }
}
