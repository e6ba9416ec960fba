//! # tursiops
//!
//! Fin hydrodynamics and turning manoeuvres of bionic underwater robots. This facade
//! crate re-exports the workspace crates and adds [`Simulation`]: robot + force model +
//! gait + integrator -> trajectory + turning metrics.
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

mod error;
mod simulation;

pub use error::Error;
pub use simulation::{ComponentDerivatives, Simulation, SimulationResult, Stability, Trajectory};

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
