//! Rigid-body dynamics of a swimming robot: the body-frame Kirchhoff equations with added
//! mass (the paper's eqs. 47-48, corrected; see `docs/MODEL.md`), attitude on the unit
//! quaternions, and the integrators that advance them.
//!
//! With generalised momentum `P = (p, h) = M nu`, `M = M_RB + M_A` (6x6, symmetric) and
//! `nu = (v, omega)` in the body frame:
//!
//! ```text
//! dp/dt = p x omega + F
//! dh/dt = h x omega + p x v + tau        (p x v: the Munk moment, dropped by eq. 48)
//! dx/dt = R v,   dq/dt = q (0, omega) / 2
//! ```
//!
//! ```
//! use tursiops_dynamics::{BodyDynamics, DynamicsOptions};
//! use tursiops_robot::{Robot, Vec3};
//! let robot = Robot::dolphin()?;
//! let dynamics = BodyDynamics::from_robot(&robot, DynamicsOptions::default())?;
//! let e = dynamics.kinetic_energy(&Vec3::new(0.3, 0.0, 0.0), &Vec3::zeros());
//! assert!((e - 0.5 * (15.020 + 1.459) * 0.09).abs() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod body;
mod dopri5;
mod error;
mod integrators;
mod simulator;
mod state;

pub use body::{BodyDynamics, DynamicsOptions};
pub use dopri5::{AdaptiveRun, Dopri5};
pub use error::DynamicsError;
pub use integrators::{
    Integrator, IntegratorKind, MAX_RATE_RAD_S, MAX_SPEED_M_S, OdeSystem, Rk4, SemiImplicitEuler,
    check_divergence, finish_step, integrate,
};
pub use simulator::{FreeBody, Simulator, kirchhoff_derivative};
pub use state::{STATE_DIM, State, StateVector};
