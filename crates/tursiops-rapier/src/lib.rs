//! The rapier3d-backed multibody integrator of tursiops (adapter crate, behind the
//! facade's `rapier` feature, `--integrator rapier` in the CLI).
//!
//! Every link of the robot is a rapier rigid body with the URDF's mass and inertia; the
//! links hang from the body link on rapier *multibody* joints (reduced coordinates), one
//! per URDF joint, each a kinematic degree of freedom whose velocity is set every step so
//! that it lands on the gait's angle. The fins' and the head's inertia therefore react on
//! the body, which the native integrators (one rigid body with the rest-pose composite
//! inertia, as in the paper) leave out. Links on fixed joints, or on joints the gait
//! holds still ([`JointTrajectory::constant_angle`](tursiops_robot::JointTrajectory::constant_angle), or from a later time on,
//! [`JointTrajectory::held_from`](tursiops_robot::JointTrajectory::held_from)), are merged into their parent's rigid body (from that
//! time on): a smaller multibody, the same motion.
//!
//! Rapier knows nothing of the fluid. This adapter adds it in two parts (details and the
//! derivation in `docs/MODEL.md`, "The rapier backend"):
//!
//! 1. The force model's wrench (about the body origin, body frame) is applied to the
//!    body link every step. The joints are rigid, so a force on a fin and the same force
//!    on the body at the same point move the multibody alike.
//! 2. The added mass enters through the conservation of the total (body + fluid)
//!    impulse, which is what the Kirchhoff equations say: after rapier's step has moved
//!    the rigid multibody, the body's twist is replaced by the one that carries the
//!    rigid momentum rapier produced plus the fluid impulse `M_A nu` of the step before,
//!    `(H + M_A) nu_new = H nu_rapier + M_A nu_old` (6x6, body axes). Being a solve with
//!    the full mass matrix, this is stable however large the added mass is compared to
//!    the body's (sway: 20.7 kg of fluid on a 15.0 kg dolphin), and the Coriolis and Munk
//!    terms of the added mass come out of it without being written down.
//!
//! Optional tank walls (the paper's 6.0 x 4.0 x 1.5 m tank) are fixed colliders; the
//! robot's URDF collision primitives collide with them.
//!
//! ```
//! use tursiops_dynamics::{BodyDynamics, DynamicsOptions, State};
//! use tursiops_rapier::{RapierOptions, RapierSimulator};
//! use tursiops_robot::{JointMotion, JointTrajectory, Robot, Vec3};
//!
//! /// Every joint held at zero.
//! struct Still;
//! impl JointTrajectory for Still {
//!     fn sample(&self, _t: f64, out: &mut [JointMotion]) {
//!         out.fill(JointMotion::default());
//!     }
//!     fn period_s(&self) -> f64 {
//!         1.0
//!     }
//! }
//!
//! let robot = Robot::dolphin()?;
//! let start = State::new(Vec3::zeros(), Default::default(), Vec3::new(0.3, 0.0, 0.0), Vec3::zeros());
//! let mut sim = RapierSimulator::new(&robot, &(), &Still, RapierOptions::default(), &start)?;
//! let e0 = sim.kinetic_energy_j();
//! for _ in 0..1000 {
//!     sim.step()?;
//! }
//! // Coasting straight ahead: nothing changes.
//! assert!((sim.kinetic_energy_j() - e0).abs() < 1e-9 * e0);
//! assert!((sim.state().position().x - 0.3).abs() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod convert;
mod simulator;
mod tank;

pub use simulator::RapierSimulator;
pub use tank::Tank;

/// The version of rapier3d this adapter is built against.
pub const RAPIER_VERSION: &str = "0.36";

#[doc(hidden)]
pub use rapier3d_f64 as rapier;

/// Whether the rapier backend can run simulations in this build (always, since 0.1).
#[must_use]
pub fn available() -> bool {
    true
}

/// Options of the rapier backend.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RapierOptions {
    /// Time step, s (default 0.001).
    pub dt_s: f64,
    /// Restrict the body to surge, sway and yaw (the paper's eq. 50), as the native
    /// integrators' planar mode does (default `false`).
    pub planar: bool,
    /// Keep the Munk moment (default `true`); `false` cancels it, as the paper's eq. 48.
    pub munk_moment: bool,
    /// Tank walls as colliders (default none: open water).
    pub tank: Option<Tank>,
}

impl Default for RapierOptions {
    fn default() -> Self {
        RapierOptions {
            dt_s: 1e-3,
            planar: false,
            munk_moment: true,
            tank: None,
        }
    }
}
