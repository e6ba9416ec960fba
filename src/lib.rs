//! # tursiops
//!
//! Fin hydrodynamics and turning manoeuvres of bionic underwater robots. This facade
//! re-exports the workspace's crates and adds [`Simulation`]: robot + force model + gait +
//! integrator -> trajectory + turning metrics.
//!
//! ```
//! use tursiops::{GaitParams, Pattern, Simulation};
//! let result = Simulation::dolphin()?
//!     .gait(GaitParams { pattern: Pattern::HeadOffset, head_offset_rad: 0.5, ..GaitParams::default() })
//!     .duration_s(20.0)
//!     .run()?;
//! assert!(result.metrics.yaw_rate_rad_s > 0.0); // head to the left: a left turn
//! # Ok::<(), tursiops::Error>(())
//! ```
//!
//! ## The crates
//!
//! | module | crate | what it holds |
//! | --- | --- | --- |
//! | [`robot`] | `tursiops-robot` | [`Robot`]: URDF + hydro annotations, fin kinematics, inertia |
//! | [`hydro`] | `tursiops-hydro` | [`ForceModel`], the quasi-steady, resistive and Lighthill theories, [`hydro::Composite`], model files ([`ModelSpec`]) |
//! | [`dynamics`] | `tursiops-dynamics` | Kirchhoff equations with added mass, [`IntegratorKind`] |
//! | [`gait`] | `tursiops-gait` | [`PatternGait`] (the paper's patterns), [`gait::SinusoidalGait`], gait files |
//! | [`metrics`] | `tursiops-metrics` | [`metrics::turning_metrics`] of any planar path, [`metrics::heading_response`] |
//! | [`control`] | (here) | joint commands, [`control::Controller`], heading and waypoint controllers |
//! | `rapier` | `tursiops-rapier` | the rapier3d multibody backend, with the `rapier` feature |
//!
//! Validation against reported results and calibration are in the `tursiops-calibrate`
//! crate, which uses this one.
//!
//! ## Guide
//!
//! **Your own force model.** Implement [`ForceModel`] (the wrench about the body origin,
//! body frame, from the body's velocity and each fin's kinematics), add it to a model file's
//! components with [`hydro::Composite`], and hand it to [`Simulation::model`]:
//!
//! ```
//! use tursiops::hydro::{Composite, ForceInput, ForceModel, ModelSpec, Wrench};
//! use tursiops::{Simulation, Vec3};
//!
//! struct YawDamper(f64);
//! impl ForceModel for YawDamper {
//!     fn wrench(&self, input: &ForceInput<'_>) -> Wrench {
//!         let r = input.body.angular_velocity_rad_s.z;
//!         Wrench { force: Vec3::zeros(), torque: Vec3::new(0.0, 0.0, -self.0 * r) }
//!     }
//!     fn name(&self) -> &str { "yaw-damper" }
//! }
//! let sim = Simulation::dolphin()?;
//! let paper = ModelSpec::paper()?.build(sim.robot())?;
//! let model = Composite::new("paper + damper", vec![Box::new(paper), Box::new(YawDamper(0.5))]);
//! let result = sim.model(Box::new(model)).duration_s(10.0).run()?;
//! assert!(result.metrics.speed_m_s.is_finite());
//! # Ok::<(), tursiops::Error>(())
//! ```
//!
//! **Your own robot.** Write a URDF and a `*.hydro.toml` beside it (fin areas, chords,
//! aspect ratios, added mass, fluid; see `robots/dolphin.hydro.toml`), then
//! `Robot::load("my_robot.hydro.toml")` and `Simulation::new(robot, model)`. Errors name
//! the file, key and value.
//!
//! **Your own gait.** The paper's patterns are [`GaitParams`]; any joint motion is a
//! [`robot::JointTrajectory`], for example a [`gait::SinusoidalGait`], given to
//! [`Simulation::custom_gait`]:
//!
//! ```
//! use tursiops::gait::SinusoidalGait;
//! use tursiops::Simulation;
//! let sim = Simulation::dolphin()?;
//! let gait = SinusoidalGait::builder(sim.robot())
//!     .joint("caudal", 0.25, 1.2, 0.0, 0.0)?
//!     .build()?;
//! let result = sim.custom_gait(Box::new(gait)).duration_s(20.0).run()?;
//! assert!(result.metrics.surge_m_s > 0.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **Closed loop.** [`Simulation::start`] gives a [`Stepper`]: one control interval per
//! step, the state and joints between steps, joint commands through the servos (URDF
//! limits, the hydro file's lag). A [`control::Controller`] is called at every tick by
//! [`Simulation::run_controlled`]; [`control::HeadingController`] and
//! [`control::WaypointController`] use the paper's turning patterns as actuators:
//!
//! ```
//! use tursiops::control::{HeadingController, HeadingGains};
//! use tursiops::Simulation;
//! let sim = Simulation::dolphin()?.duration_s(40.0);
//! let mut control = HeadingController::new(sim.robot(), 0.8, HeadingGains::default())?;
//! let result = sim.run_controlled(&mut control)?;
//! assert!(result.trajectory.yaw_rad.last().unwrap() > &0.6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **The metrics alone.** [`metrics::turning_metrics`] takes any planar path (time, x, y,
//! optionally the heading): steady state, yaw rate over whole cycles, a circle fit. It
//! depends on nothing else here.

pub mod control;
mod error;
mod simulation;
pub mod spec;
pub mod sweep;
pub mod work_precision;

pub use error::Error;
pub use simulation::{
    ClipCounts, ComponentDerivatives, ComponentMean, DEFAULT_CONTROL_RATE_HZ, DEFAULT_TOLERANCE,
    Explanation, ForceColumn, JointHold, MAX_RECORDED_ROWS, MAX_STEPS, Record, RecordedRow,
    RowSink, Simulation, SimulationResult, Stability, Stepper, Trajectory, pattern_gait,
    simulation_size,
};

pub use tursiops_dynamics as dynamics;
pub use tursiops_gait as gait;
pub use tursiops_hydro as hydro;
pub use tursiops_metrics as metrics;
#[cfg(feature = "rapier")]
pub use tursiops_rapier as rapier;
pub use tursiops_robot as robot;

pub use tursiops_dynamics::{DynamicsOptions, IntegratorKind, State};
pub use tursiops_gait::{Direction, GaitParams, Pattern, PatternGait};
pub use tursiops_hydro::{ForceModel, ModelSpec};
pub use tursiops_metrics::TurningMetrics;
pub use tursiops_robot::{Robot, Vec3};
