//! Hydrodynamic force models for tursiops.
//!
//! A [`ForceModel`] maps the body's velocity and every fin's body-frame kinematics to the
//! hydrodynamic (and hydrostatic) wrench about the centre of mass, in the body frame.
//! Models compose by summation ([`Composite`]) and are selected from TOML files
//! ([`ModelSpec`]). Added mass is not a force model: it belongs to the dynamics' mass
//! matrix.
//!
//! ```
//! use tursiops_hydro::{ForceInput, ForceModel, ModelSpec, BodyState};
//! use tursiops_robot::{Kinematics, Robot};
//! let robot = Robot::dolphin()?;
//! let model = ModelSpec::paper()?.build(&robot)?;
//! let kin = Kinematics::new(&robot);
//! let still = BodyState::default();
//! let w = model.wrench(&ForceInput::new(&robot, &kin, &still, 0.0));
//! // Neutrally buoyant with the centre of buoyancy above the centre of mass: at rest and
//! // level, nothing acts.
//! assert!(w.force.norm() < 1e-9 && w.torque.norm() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod force_model;
pub mod hull;
pub mod hydrostatics;
mod kernels;
pub mod lighthill;
pub mod munk;
pub mod quasi_steady;
pub mod resistive;
mod spec;
pub mod unsteady_foil;
pub mod validity;
pub mod vehicle;

// The trait, the state it reads and the composition of models, the model files, and the
// main type of each theory; each theory's details stay in its module.
pub use error::HydroError;
pub use force_model::{BodyState, Composite, ForceInput, ForceModel, Part, Wrench};
pub use hull::HullForces;
pub use hydrostatics::Hydrostatics;
pub use lighthill::Lighthill;
pub use munk::MunkRelief;
pub use quasi_steady::QuasiSteady;
pub use resistive::Resistive;
pub use spec::{ComponentSpec, ModelSpec};
pub use unsteady_foil::UnsteadyFoil;

/// The paper's quasi-steady model file, compiled in (`models/paper-quasi-steady.toml`).
pub const PAPER_MODEL: &str = include_str!("../../../models/paper-quasi-steady.toml");

pub use tursiops_robot::Vec3;
